!nshell=abc,xk0=3
nshell=4
