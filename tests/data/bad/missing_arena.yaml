# expect: 2:1: missing required key 'arena'
duration: 10
