# expect: 2:1: must be a map of keys, got 'just some words'
just some words
