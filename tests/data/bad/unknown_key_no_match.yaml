# expect: 4:1: unknown key 'zzzzzzzz' in the world (valid keys: name, seed
duration: 10
arena: {size: [4, 4, 4]}
zzzzzzzz: 1
