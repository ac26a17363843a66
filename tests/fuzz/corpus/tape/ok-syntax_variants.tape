// libconfuse syntax that must keep working: comments of three kinds, quotes,
/* hexadecimal and octal integers, repeated keys (the last wins), several keys on a line,
   booleans as on/off, CRLF line ends, a missing final newline */
nshell = 0x0A   # hexadecimal: 10
mcsweeps = 010  // octal, as strtol reads it: 8
xk0 = "30"
c0 = '-0.75'
dmax = 1.7 stepsize = 0.2
w = 1.0
w = 3.25
quiet = on
F = 1e-1
z_adhesion = -15.771934