# A misspelt key: the reference ignores it silently, we refuse it.
nshell=10
# dmax is the max. bond length
dmx=1.5
stepsize=0.15
