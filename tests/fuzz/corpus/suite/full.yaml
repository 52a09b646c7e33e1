name: full
generate_full: true
