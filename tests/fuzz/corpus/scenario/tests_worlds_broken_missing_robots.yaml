# expect: 2:1: missing required key 'robots'
version: 1
patrol:
  - robots: [1]
    polynomials: ["x - 1"]
