# expect: 2:7: it contains a control character
name: "bad\tname"
duration: 1
arena: {size: [4, 4, 4]}
