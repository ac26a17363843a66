# An unknown binding mode.
nshell = 10
binding = exclusiv
