nshell=10
dmax=0.9
