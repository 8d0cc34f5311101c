# expect: 1:1: is empty
