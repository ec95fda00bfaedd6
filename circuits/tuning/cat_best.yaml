# tools/cat_search.py best: score 0.1495, fall None, speed 0.585 m/s (generation 11)
set:
  "roll_tone": 0.40121387625412247
  "roll_k_stance": 0.9994184267799812
  "roll_k_swing": 0.0007046958230100779
  "roll_kp": 29.93456968719701
  "roll_kv": "0.48585874114149596 s"
  "roll_k_len": 21.790581364553486
  "roll_kv_len": "0.33442888080947125 s"
  "coord_contra": 0.07854290473963776
  "coord_contra_fore": 0.6009965030109697
  "coord_touch": 0.8387701069745251
  "coord_ipsi": 1.5673798180601792
  "coord_fore_hold": 0.7542930383483342
  "coord_fore_gate": 0.10894141543431549
  "coord_swing_delay": "71.71578344698851 ms"
  "coord_land_delay": "193.42781134592397 ms"
  "coord_land_force": "2.3285576696110155 N"
  "pitch_k_fore": 1.949938331191576
  "pitch_k_hind": 0.8546387131015176
  "pitch_kp": 1.3123717265094133
  "pitch_kv": "0.6632683550442068 s"
  "trunk_com": "2.3457613355057667 cm"
  "body.girdles.hip.pitch": "7.641651552945374 deg"
  "body.girdles.shoulder.pitch": "-2.803475223558193 deg"
