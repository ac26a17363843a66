# Integer keys refuse real numbers, like libconfuse ("3.0" too).
nshell = 3.0
mcsweeps = 3.5
xk0 = 20
