# A binding table without binding = table.
nshell = 10
binding = exclusive
binding_table = {"cmc:cmc=1"}
