# nshell must be at least 1
nshell=0
