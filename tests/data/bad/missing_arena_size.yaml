# expect: 3:8: missing required key 'size' in 'arena'
duration: 10
arena: {restitution: 1}
