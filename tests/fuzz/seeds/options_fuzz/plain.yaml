gate_probability: 0.99
joseph: false
vertical_channel: hold
covariance_interval: 0.05
