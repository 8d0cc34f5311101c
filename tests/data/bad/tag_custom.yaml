# expect: 3:8: explicit YAML tag '!python/object' is not supported
duration: 1
arena: !python/object {size: [4, 4, 4]}
