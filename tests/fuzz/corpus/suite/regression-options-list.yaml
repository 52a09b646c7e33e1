name: t
forces: [truth]
estimators:
  - {name: lm, options: [window, 5]}
datasets:
  - {scenario: chicane}
