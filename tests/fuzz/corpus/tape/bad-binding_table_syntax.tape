# binding_table entries must be quoted strings: '=' cannot be in an unquoted word.
nshell = 10
binding = table
binding_table = {cmc:cmc=1}
