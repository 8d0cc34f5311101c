# expect: 2:11: explicit YAML tag '!!str' is not supported
duration: !!str 5
arena: {size: [4, 4, 4]}
