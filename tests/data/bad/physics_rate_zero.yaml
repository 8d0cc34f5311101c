# expect: 3:17: 'rate' must be in (0, 100000] Hz, got 0
duration: 10
physics: {rate: 0}
arena: {size: [4, 4, 4]}
