a: 1.5
b: -2e3
c: [1, 2, 3]
v: [0, 0.5, 1]
s: text
f: true
n: {a: 1, v: [1, 2, 3], f: no}
