# Estimator tests arrive with the filters (issue 6).
