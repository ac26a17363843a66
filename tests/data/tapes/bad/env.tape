nshell = ${NSHELL}
