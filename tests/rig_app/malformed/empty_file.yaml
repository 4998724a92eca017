# expect: name: missing (required key)
