# expect: 2:11: got NaN
duration: .nan
arena: {size: [4, 4, 4]}
