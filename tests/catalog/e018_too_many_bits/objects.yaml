bits:
  B0: bit number 0
  B1: bit number 1
  B2: bit number 2
  B3: bit number 3
  B4: bit number 4
  B5: bit number 5
  B6: bit number 6
  B7: bit number 7
  B8: bit number 8
  B9: bit number 9
  B10: bit number 10
  B11: bit number 11
  B12: bit number 12
  B13: bit number 13
  B14: bit number 14
  B15: bit number 15
  B16: bit number 16
empty_hand: "00000000000000000"
classes: {}
