# expect: 2:7: it names a directory ('.' or '..')
name: ..
duration: 1
arena: {size: [4, 4, 4]}
