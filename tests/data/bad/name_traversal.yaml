# expect: 2:7: must be a single safe file name
name: ../../../../tmp/escaped
duration: 1
arena: {size: [4, 4, 4]}
