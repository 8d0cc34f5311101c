# expect: 4:17: 'width' must be in [16, 8192], got 2
duration: 10
arena: {size: [4, 4, 4]}
render: {width: 2}
