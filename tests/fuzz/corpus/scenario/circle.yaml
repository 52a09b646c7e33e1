scenario: circle
road: 0.4
