!nshell=5
nshell=4
mcsweeps=10
