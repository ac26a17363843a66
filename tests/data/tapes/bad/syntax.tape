# syntax errors; scanning goes on after each
nshell
dmax = 1.7
c0 = {0.5, 0.6}
w += 1
stepsize =
= 3
xk0 = "20
