nshell=10


stepsize = 0
