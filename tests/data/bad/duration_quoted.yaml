# expect: 2:11: got the quoted string '5'
duration: "5"
arena: {size: [4, 4, 4]}
