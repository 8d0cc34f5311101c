# expect: 2:1: must be a map of keys, got a single value
just some words
