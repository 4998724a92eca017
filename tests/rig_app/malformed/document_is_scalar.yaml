# expect: expected a scenario (a map
just some words
