# tools/cat_search.py best: score 0.2462, fall None, speed 0.576 m/s (generation 35)
set:
  "roll_tone": 0.4999988312114539
  "roll_k_stance": 0.40953130644855484
  "roll_k_swing": 0.7088300411603241
  "roll_kp": 9.197959101780224
  "roll_kv": "0.24156089847262127 s"
  "roll_k_len": 23.467178093087377
  "roll_kv_len": "0.4826364486612805 s"
  "coord_contra": 0.3886921290919227
  "coord_contra_fore": 0.3360469956841321
  "coord_touch": 1.1798602261805469
  "coord_ipsi": 1.444512168103552
  "coord_fore_hold": 0.39274114248476455
  "coord_fore_gate": 0.5126070466734872
  "coord_swing_delay": "179.59007884179238 ms"
  "coord_land_delay": "92.0885455217122 ms"
  "coord_land_force": "9.859951714479589 N"
  "pitch_k_fore": 1.7399150849157643
  "pitch_k_hind": 0.0923390084510025
  "pitch_kp": 17.15986759668898
  "pitch_kv": "0.4463867267866697 s"
  "trunk_com": "1.9268310411090859 cm"
  "body.girdles.hip.pitch": "7.413332847038291 deg"
  "body.girdles.shoulder.pitch": "-3.2386910936837356 deg"
