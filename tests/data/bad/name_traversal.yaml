# expect: 2:7: the world's name '../../../../tmp/escaped' must be 1-64 bytes of UTF-8 without control characters
name: ../../../../tmp/escaped
duration: 1
arena: {size: [4, 4, 4]}
