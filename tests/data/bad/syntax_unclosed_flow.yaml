# expect: 3:23: YAML syntax error: illegal flow end
duration: 10
arena: {size: [1, 2, 3}
communities: []
