nshell = = 4
