# The whole cat's start state (issue 10): its own walk, written by tools/cat_start.py --walk --a 0.35 --settle 10.0 --scenario cat_rigs:
# cat_rigs stopped at 10.8630 s (LH period 0.780 s; roll -0.74 deg, pitch -6.37 deg, speed 0.674 m/s; paws down: ..RHLF..).
# Regenerate with the same command.
set:
  "LH.npg.extensor.H.xp.init": 0.0
  "LH.npg.extensor.Q.xp.init": 0.0
  "LH.npg.extensor.T1.xp.init": 0.0
  "LH.npg.extensor.T2.xp.init": 0.0
  "LH.npg.extensor.IP.xp.init": 2.709999999999999
  "LH.npg.flexor.H.xp.init": 3.9115439622689148
  "LH.npg.flexor.Q.xp.init": 3.9115439622616517
  "LH.npg.flexor.T1.xp.init": 2.400054632665339
  "LH.npg.flexor.T2.xp.init": 0.0
  "LH.npg.flexor.IP.xp.init": 0.0
  "RH.npg.extensor.H.xp.init": 3.911543962458248
  "RH.npg.extensor.Q.xp.init": 3.911543962458232
  "RH.npg.extensor.T1.xp.init": 2.2518992221314456
  "RH.npg.extensor.T2.xp.init": 0.0
  "RH.npg.extensor.IP.xp.init": 0.0
  "RH.npg.flexor.H.xp.init": 0.0
  "RH.npg.flexor.Q.xp.init": 0.0
  "RH.npg.flexor.T1.xp.init": 0.0
  "RH.npg.flexor.T2.xp.init": 0.0
  "RH.npg.flexor.IP.xp.init": 2.709999999999999
  "LF.npg.extensor.H.xp.init": 3.9115439624590036
  "LF.npg.extensor.Q.xp.init": 3.9115439624590036
  "LF.npg.extensor.T1.xp.init": 1.6091272132279724
  "LF.npg.extensor.T2.xp.init": 0.0
  "LF.npg.extensor.IP.xp.init": 0.0
  "LF.npg.flexor.H.xp.init": 0.0
  "LF.npg.flexor.Q.xp.init": 0.0
  "LF.npg.flexor.T1.xp.init": 0.0
  "LF.npg.flexor.T2.xp.init": 0.0
  "LF.npg.flexor.IP.xp.init": 2.709999999999999
  "RF.npg.extensor.H.xp.init": 3.85830551134578
  "RF.npg.extensor.Q.xp.init": 3.810602409878118
  "RF.npg.extensor.T1.xp.init": 0.3460644213450486
  "RF.npg.extensor.T2.xp.init": 0.0
  "RF.npg.extensor.IP.xp.init": 0.0
  "RF.npg.flexor.H.xp.init": 0.0
  "RF.npg.flexor.Q.xp.init": 0.0
  "RF.npg.flexor.T1.xp.init": 0.0
  "RF.npg.flexor.T2.xp.init": 0.0
  "RF.npg.flexor.IP.xp.init": 2.7099547383908593
  "LH.npg.extensor.H.xm.init": 1.0
  "LH.npg.extensor.Q.xm.init": 4.693691006110576e-12
  "LH.npg.extensor.T1.xm.init": 1.0
  "LH.npg.extensor.T2.xm.init": 1.0
  "LH.npg.extensor.IP.xm.init": 7.233037179165395e-25
  "LH.npg.flexor.H.xm.init": 4.3503901913900654e-13
  "LH.npg.flexor.Q.xm.init": 1.219452353047073e-31
  "LH.npg.flexor.T1.xm.init": 0.0033697574032221
  "LH.npg.flexor.T2.xm.init": 1.0
  "LH.npg.flexor.IP.xm.init": 1.0
  "RH.npg.extensor.H.xm.init": 9.660599030968742e-16
  "RH.npg.extensor.Q.xm.init": 1.2294577902122146e-28
  "RH.npg.extensor.T1.xm.init": 0.03150762358233601
  "RH.npg.extensor.T2.xm.init": 1.0
  "RH.npg.extensor.IP.xm.init": 1.0
  "RH.npg.flexor.H.xm.init": 1.0
  "RH.npg.flexor.Q.xm.init": 1.0643860268487342e-14
  "RH.npg.flexor.T1.xm.init": 1.0
  "RH.npg.flexor.T2.xm.init": 1.0
  "RH.npg.flexor.IP.xm.init": 3.92251595489083e-30
  "LF.npg.extensor.H.xm.init": 5.68483134778969e-20
  "LF.npg.extensor.Q.xm.init": 2.3068884255080915e-28
  "LF.npg.extensor.T1.xm.init": 0.011896173096348535
  "LF.npg.extensor.T2.xm.init": 1.0
  "LF.npg.extensor.IP.xm.init": 1.0
  "LF.npg.flexor.H.xm.init": 1.0
  "LF.npg.flexor.Q.xm.init": 5.893374136931291e-19
  "LF.npg.flexor.T1.xm.init": 1.0
  "LF.npg.flexor.T2.xm.init": 1.0
  "LF.npg.flexor.IP.xm.init": 1.2841395949326118e-38
  "RF.npg.extensor.H.xm.init": 0.0029725935940893167
  "RF.npg.extensor.Q.xm.init": 9.272722796152435e-12
  "RF.npg.extensor.T1.xm.init": 0.558795037029527
  "RF.npg.extensor.T2.xm.init": 0.10306996256698685
  "RF.npg.extensor.IP.xm.init": 1.0
  "RF.npg.flexor.H.xm.init": 1.0
  "RF.npg.flexor.Q.xm.init": 0.0308436719152349
  "RF.npg.flexor.T1.xm.init": 1.0
  "RF.npg.flexor.T2.xm.init": 1.0
  "RF.npg.flexor.IP.xm.init": 3.511119738828231e-05
  "LH.pfcm.P.y.init": 0.0
  "LH.pfcm.S.y.init": 0.0
  "LH.pfcm.T.y.init": 0.0
  "RH.pfcm.P.y.init": 0.0
  "RH.pfcm.S.y.init": 0.0
  "RH.pfcm.T.y.init": 0.0
  "LF.pfcm.P.y.init": 0.0
  "LF.pfcm.S.y.init": 0.0
  "LF.pfcm.T.y.init": 0.0
  "RF.pfcm.P.y.init": 0.0
  "RF.pfcm.S.y.init": 0.0
  "RF.pfcm.T.y.init": 0.0
  "LH.pfcm.R.y.init": 0.0
  "RH.pfcm.R.y.init": 0.0
  "LF.pfcm.R.y.init": 0.0
  "RF.pfcm.R.y.init": 0.0
  "LH.pfcm.X.y.init": 0.0
  "RH.pfcm.X.y.init": 0.0
  "LF.pfcm.X.y.init": 0.0
  "RF.pfcm.X.y.init": 0.0
  "LH.land.clock.t.init": "0.2730000000000002 s"
  "RH.land.clock.t.init": "0.0 s"
  "LF.land.clock.t.init": "0.0 s"
  "RF.land.clock.t.init": "0.0 s"
  "sLH.swing_long.t.init": "0.2730000000000002 s"
  "sLH.swing_land.t.init": "0.2730000000000002 s"
  "sRH.swing_long.t.init": "0.0 s"
  "sRH.swing_land.t.init": "0.0 s"
  "sLF.swing_long.t.init": "0.0 s"
  "sLF.swing_land.t.init": "0.0 s"
  "sRF.swing_long.t.init": "0.0 s"
  "sRF.swing_land.t.init": "0.0 s"
  "sLH.loaded.on.init": 0.0
  "sRH.loaded.on.init": 1.0
  "sLF.loaded.on.init": 1.0
  "sRF.loaded.on.init": 0.0
  "lat.LH.bore.on.init": 0.0
  "lat.RH.bore.on.init": 1.0
  "lat.LF.bore.on.init": 1.0
  "lat.RF.bore.on.init": 0.0
  "lat.LH.load.xp.init": -3.1423538126400725
  "lat.LH.hold.xp.init": -0.9999999999999994
  "lat.LH.light.xp.init": 0.9999999999999994
  "lat.LH.fall_in.xp.init": 0.0
  "lat.LH.up.xp.init": -0.04285994153732472
  "lat.LH.down.xp.init": 0.04285994153732472
  "lat.LH.to_l.xp.init": -0.0926277226601083
  "lat.LH.to_r.xp.init": 0.0926277226601083
  "lat.LH.s_abd.xp.init": -0.09380815006909526
  "lat.LH.s_add.xp.init": 0.09380815006909557
  "lat.RH.load.xp.init": 7.660544783549423
  "lat.RH.hold.xp.init": 0.8706606112310922
  "lat.RH.light.xp.init": -0.8706606112310922
  "lat.RH.fall_in.xp.init": 0.0
  "lat.RH.up.xp.init": -0.04285994153732472
  "lat.RH.down.xp.init": 0.04285994153732472
  "lat.RH.to_l.xp.init": -0.0926277226601083
  "lat.RH.to_r.xp.init": 0.0926277226601083
  "lat.RH.s_abd.xp.init": 0.07506583484169731
  "lat.RH.s_add.xp.init": -0.07506583484169699
  "lat.LF.load.xp.init": 9.305138776175395
  "lat.LF.hold.xp.init": 1.155443179176129
  "lat.LF.light.xp.init": -1.155443179176129
  "lat.LF.fall_in.xp.init": 0.0
  "lat.LF.up.xp.init": -0.04285994153732472
  "lat.LF.down.xp.init": 0.04285994153732472
  "lat.LF.to_l.xp.init": -0.0926277226601083
  "lat.LF.to_r.xp.init": 0.0926277226601083
  "lat.LF.s_abd.xp.init": 0.13895981760729623
  "lat.LF.s_add.xp.init": -0.13895981760729645
  "lat.RF.load.xp.init": -3.1423538126400725
  "lat.RF.hold.xp.init": -0.9999999999999994
  "lat.RF.light.xp.init": 0.9999999999999994
  "lat.RF.fall_in.xp.init": 0.0
  "lat.RF.up.xp.init": -0.04285994153732472
  "lat.RF.down.xp.init": 0.04285994153732472
  "lat.RF.to_l.xp.init": -0.0926277226601083
  "lat.RF.to_r.xp.init": 0.0926277226601083
  "lat.RF.s_abd.xp.init": 0.07533446238650694
  "lat.RF.s_add.xp.init": -0.07533446238650761
  "pitch.LH.s.xp.init": 0.2203765368054994
  "pitch.RH.s.xp.init": 0.2203765368054994
  "pitch.LF.s.xp.init": -0.2203765368054994
  "pitch.RF.s.xp.init": -0.2203765368054994
  "LH.npg.extensor.PF.xp.init": 0.2474153149685793
  "LH.npg.extensor.NF.xp.init": -4.89886028685652
  "LH.npg.flexor.PF.xp.init": 1.1846562075798246
  "LH.npg.flexor.NF.xp.init": 1.2613751696807027
  "RH.npg.extensor.PF.xp.init": 1.751580261931902
  "RH.npg.extensor.NF.xp.init": 3.9995481972391604
  "RH.npg.flexor.PF.xp.init": -0.6608508272953623
  "RH.npg.flexor.NF.xp.init": 8.643403309181448
  "LF.npg.extensor.PF.xp.init": 0.829104653969504
  "LF.npg.extensor.NF.xp.init": 15.635076284078211
  "LF.npg.flexor.PF.xp.init": -0.36745906552097063
  "LF.npg.flexor.NF.xp.init": 7.469836262083884
  "RF.npg.extensor.PF.xp.init": -0.6950278428928508
  "RF.npg.extensor.NF.xp.init": -2.3925954733565655
  "RF.npg.flexor.PF.xp.init": 2.342054648019057
  "RF.npg.flexor.NF.xp.init": -3.3682185920762286
  "LH.swing.fb1.SN.xp.init": 0.24935865617643097
  "LH.swing.fb2.SN.xp.init": 0.05507778981860538
  "LH.touchdown.fb1.SN.xp.init": 0.05507778981860538
  "LH.propulsion.fb1.SN.xp.init": 1.0236205226006492
  "LH.stance.fb1.SN.xp.init": 0.05196510495504108
  "LH.stance.fb2.SN.xp.init": 0.0010113971314347854
  "LH.stance.fb3.SN.xp.init": 0.22439651087373585
  "LH.stance.fb4.SN.xp.init": 1.05288274059705
  "LH.stance.fb5.SN.xp.init": 0.09896612598743171
  "LH.stance.fb6.SN.xp.init": 0.09896612598743171
  "LH.stance.fb7.SN.xp.init": 0.09896612598743171
  "RH.swing.fb1.SN.xp.init": 0.39515209503072635
  "RH.swing.fb2.SN.xp.init": -0.08948885916140219
  "RH.touchdown.fb1.SN.xp.init": -0.08948885916140219
  "RH.propulsion.fb1.SN.xp.init": -1.584919672134937
  "RH.stance.fb1.SN.xp.init": 0.17543381489049456
  "RH.stance.fb2.SN.xp.init": 0.0899954819723916
  "RH.stance.fb3.SN.xp.init": 0.15638621865153995
  "RH.stance.fb4.SN.xp.init": -0.9928863002551529
  "RH.stance.fb5.SN.xp.init": 0.7006321047727607
  "RH.stance.fb6.SN.xp.init": 0.7006321047727607
  "RH.stance.fb7.SN.xp.init": 0.7006321047727607
  "LF.swing.fb1.SN.xp.init": -0.22349181310419414
  "LF.swing.fb2.SN.xp.init": -0.22349181310419414
  "LF.swing.fb3.SN.xp.init": -0.22349181310419414
  "LF.swing.fb4.SN.xp.init": -0.22349181310419414
  "LF.swing.fb5.SN.xp.init": -1.9962587286666977
  "LF.touchdown.fb1.SN.xp.init": -1.9962587286666977
  "LF.stance.fb1.SN.xp.init": 0.0987313961908511
  "LF.stance.fb2.SN.xp.init": 0.0987313961908511
  "LF.stance.fb3.SN.xp.init": 0.0987313961908511
  "LF.stance.fb4.SN.xp.init": 0.06190522885223463
  "RF.swing.fb1.SN.xp.init": 0.31841092960381145
  "RF.swing.fb2.SN.xp.init": 0.31841092960381145
  "RF.swing.fb3.SN.xp.init": 0.31841092960381145
  "RF.swing.fb4.SN.xp.init": 0.31841092960381145
  "RF.swing.fb5.SN.xp.init": 1.2145786331052437
  "RF.touchdown.fb1.SN.xp.init": 1.2145786331052437
  "RF.stance.fb1.SN.xp.init": -0.3585083528678554
  "RF.stance.fb2.SN.xp.init": -0.3585083528678554
  "RF.stance.fb3.SN.xp.init": -0.3585083528678554
  "RF.stance.fb4.SN.xp.init": 0.007822213579930303
  "lat.LH.load.xm.init": 0.0
  "lat.LH.hold.xm.init": 0.0
  "lat.LH.light.xm.init": 0.0
  "lat.LH.fall_in.xm.init": 0.0
  "lat.LH.up.xm.init": 0.0
  "lat.LH.down.xm.init": 0.0
  "lat.LH.to_l.xm.init": 0.0
  "lat.LH.to_r.xm.init": 0.0
  "lat.LH.s_abd.xm.init": 0.0
  "lat.LH.s_add.xm.init": 0.0
  "lat.RH.load.xm.init": 0.0
  "lat.RH.hold.xm.init": 0.0
  "lat.RH.light.xm.init": 0.0
  "lat.RH.fall_in.xm.init": 0.0
  "lat.RH.up.xm.init": 0.0
  "lat.RH.down.xm.init": 0.0
  "lat.RH.to_l.xm.init": 0.0
  "lat.RH.to_r.xm.init": 0.0
  "lat.RH.s_abd.xm.init": 0.0
  "lat.RH.s_add.xm.init": 0.0
  "lat.LF.load.xm.init": 0.0
  "lat.LF.hold.xm.init": 0.0
  "lat.LF.light.xm.init": 0.0
  "lat.LF.fall_in.xm.init": 0.0
  "lat.LF.up.xm.init": 0.0
  "lat.LF.down.xm.init": 0.0
  "lat.LF.to_l.xm.init": 0.0
  "lat.LF.to_r.xm.init": 0.0
  "lat.LF.s_abd.xm.init": 0.0
  "lat.LF.s_add.xm.init": 0.0
  "lat.RF.load.xm.init": 0.0
  "lat.RF.hold.xm.init": 0.0
  "lat.RF.light.xm.init": 0.0
  "lat.RF.fall_in.xm.init": 0.0
  "lat.RF.up.xm.init": 0.0
  "lat.RF.down.xm.init": 0.0
  "lat.RF.to_l.xm.init": 0.0
  "lat.RF.to_r.xm.init": 0.0
  "lat.RF.s_abd.xm.init": 0.0
  "lat.RF.s_add.xm.init": 0.0
  "pitch.LH.s.xm.init": 0.0
  "pitch.RH.s.xm.init": 0.0
  "pitch.LF.s.xm.init": 0.0
  "pitch.RF.s.xm.init": 0.0
  "LH.npg.extensor.PF.xm.init": 1.0
  "LH.npg.extensor.NF.xm.init": 0.0
  "LH.npg.flexor.PF.xm.init": 3.292620418541795e-24
  "LH.npg.flexor.NF.xm.init": 0.0
  "RH.npg.extensor.PF.xm.init": 1.6684685721403899e-29
  "RH.npg.extensor.NF.xm.init": 0.0
  "RH.npg.flexor.PF.xm.init": 1.0
  "RH.npg.flexor.NF.xm.init": 0.0
  "LF.npg.extensor.PF.xm.init": 5.727593809873873e-38
  "LF.npg.extensor.NF.xm.init": 0.0
  "LF.npg.flexor.PF.xm.init": 1.0
  "LF.npg.flexor.NF.xm.init": 0.0
  "RF.npg.extensor.PF.xm.init": 0.00015692147111776285
  "RF.npg.extensor.NF.xm.init": 0.0
  "RF.npg.flexor.PF.xm.init": 1.0
  "RF.npg.flexor.NF.xm.init": 0.0
  "LH.swing.fb1.SN.xm.init": 0.0
  "LH.swing.fb2.SN.xm.init": 0.0
  "LH.touchdown.fb1.SN.xm.init": 0.0
  "LH.propulsion.fb1.SN.xm.init": 0.0
  "LH.stance.fb1.SN.xm.init": 0.0
  "LH.stance.fb2.SN.xm.init": 0.0
  "LH.stance.fb3.SN.xm.init": 0.0
  "LH.stance.fb4.SN.xm.init": 0.0
  "LH.stance.fb5.SN.xm.init": 0.0
  "LH.stance.fb6.SN.xm.init": 0.0
  "LH.stance.fb7.SN.xm.init": 0.0
  "RH.swing.fb1.SN.xm.init": 0.0
  "RH.swing.fb2.SN.xm.init": 0.0
  "RH.touchdown.fb1.SN.xm.init": 0.0
  "RH.propulsion.fb1.SN.xm.init": 0.0
  "RH.stance.fb1.SN.xm.init": 0.0
  "RH.stance.fb2.SN.xm.init": 0.0
  "RH.stance.fb3.SN.xm.init": 0.0
  "RH.stance.fb4.SN.xm.init": 0.0
  "RH.stance.fb5.SN.xm.init": 0.0
  "RH.stance.fb6.SN.xm.init": 0.0
  "RH.stance.fb7.SN.xm.init": 0.0
  "LF.swing.fb1.SN.xm.init": 0.0
  "LF.swing.fb2.SN.xm.init": 0.0
  "LF.swing.fb3.SN.xm.init": 0.0
  "LF.swing.fb4.SN.xm.init": 0.0
  "LF.swing.fb5.SN.xm.init": 0.0
  "LF.touchdown.fb1.SN.xm.init": 0.0
  "LF.stance.fb1.SN.xm.init": 0.0
  "LF.stance.fb2.SN.xm.init": 0.0
  "LF.stance.fb3.SN.xm.init": 0.0
  "LF.stance.fb4.SN.xm.init": 0.0
  "RF.swing.fb1.SN.xm.init": 0.0
  "RF.swing.fb2.SN.xm.init": 0.0
  "RF.swing.fb3.SN.xm.init": 0.0
  "RF.swing.fb4.SN.xm.init": 0.0
  "RF.swing.fb5.SN.xm.init": 0.0
  "RF.touchdown.fb1.SN.xm.init": 0.0
  "RF.stance.fb1.SN.xm.init": 0.0
  "RF.stance.fb2.SN.xm.init": 0.0
  "RF.stance.fb3.SN.xm.init": 0.0
  "RF.stance.fb4.SN.xm.init": 0.0
  "LH.liftoff.window.t.init": "0.2730000000000002 s"
  "LH.swing.window.t.init": "0.2730000000000002 s"
  "LH.swing_drive.window.t.init": "0.2730000000000002 s"
  "LH.touchdown.window.t.init": "0.0 s"
  "LH.retraction.window.t.init": "0.0 s"
  "LH.retraction_top.window.t.init": "0.0 s"
  "LH.propulsion.window.t.init": "0.0 s"
  "LH.propulsion_top.window.t.init": "0.0 s"
  "LH.stance.window.t.init": "0.0 s"
  "RH.liftoff.window.t.init": "0.0 s"
  "RH.swing.window.t.init": "0.0 s"
  "RH.swing_drive.window.t.init": "0.0 s"
  "RH.touchdown.window.t.init": "0.33400000000000024 s"
  "RH.retraction.window.t.init": "0.33400000000000024 s"
  "RH.retraction_top.window.t.init": "0.33400000000000024 s"
  "RH.propulsion.window.t.init": "0.33400000000000024 s"
  "RH.propulsion_top.window.t.init": "0.33400000000000024 s"
  "RH.stance.window.t.init": "0.33400000000000024 s"
  "LF.liftoff.window.t.init": "0.0 s"
  "LF.swing.window.t.init": "0.0 s"
  "LF.swing_top.window.t.init": "0.0 s"
  "LF.retraction_top.window.t.init": "0.4315000000000003 s"
  "LF.stance_top.window.t.init": "0.4315000000000003 s"
  "LF.touchdown.window.t.init": "0.4315000000000003 s"
  "LF.propulsion.window.t.init": "0.4315000000000003 s"
  "LF.stance.window.t.init": "0.4315000000000003 s"
  "RF.liftoff.window.t.init": "0.0 s"
  "RF.swing.window.t.init": "0.0 s"
  "RF.swing_top.window.t.init": "0.0 s"
  "RF.retraction_top.window.t.init": "0.046500000000000034 s"
  "RF.stance_top.window.t.init": "0.046500000000000034 s"
  "RF.touchdown.window.t.init": "0.046500000000000034 s"
  "RF.propulsion.window.t.init": "0.046500000000000034 s"
  "RF.stance.window.t.init": "0.046500000000000034 s"
  "LH.liftoff.window.open.init": 0.0
  "LH.swing.window.open.init": 1.0
  "LH.swing_drive.window.open.init": 1.0
  "LH.touchdown.window.open.init": 0.0
  "LH.retraction.window.open.init": 0.0
  "LH.retraction_top.window.open.init": 0.0
  "LH.propulsion.window.open.init": 0.0
  "LH.propulsion_top.window.open.init": 0.0
  "LH.stance.window.open.init": 0.0
  "RH.liftoff.window.open.init": 0.0
  "RH.swing.window.open.init": 0.0
  "RH.swing_drive.window.open.init": 0.0
  "RH.touchdown.window.open.init": 0.0
  "RH.retraction.window.open.init": 0.0
  "RH.retraction_top.window.open.init": 0.0
  "RH.propulsion.window.open.init": 1.0
  "RH.propulsion_top.window.open.init": 1.0
  "RH.stance.window.open.init": 1.0
  "LF.liftoff.window.open.init": 0.0
  "LF.swing.window.open.init": 0.0
  "LF.swing_top.window.open.init": 0.0
  "LF.retraction_top.window.open.init": 0.0
  "LF.stance_top.window.open.init": 1.0
  "LF.touchdown.window.open.init": 0.0
  "LF.propulsion.window.open.init": 1.0
  "LF.stance.window.open.init": 1.0
  "RF.liftoff.window.open.init": 0.0
  "RF.swing.window.open.init": 0.0
  "RF.swing_top.window.open.init": 0.0
  "RF.retraction_top.window.open.init": 1.0
  "RF.stance_top.window.open.init": 0.0
  "RF.touchdown.window.open.init": 1.0
  "RF.propulsion.window.open.init": 0.0
  "RF.stance.window.open.init": 0.0
  "LH.liftoff.window.done.init": 1.0
  "LH.swing.window.done.init": 0.0
  "LH.swing_drive.window.done.init": 0.0
  "LH.touchdown.window.done.init": 0.0
  "LH.retraction.window.done.init": 0.0
  "LH.retraction_top.window.done.init": 0.0
  "LH.propulsion.window.done.init": 0.0
  "LH.propulsion_top.window.done.init": 0.0
  "LH.stance.window.done.init": 0.0
  "RH.liftoff.window.done.init": 0.0
  "RH.swing.window.done.init": 0.0
  "RH.swing_drive.window.done.init": 0.0
  "RH.touchdown.window.done.init": 1.0
  "RH.retraction.window.done.init": 1.0
  "RH.retraction_top.window.done.init": 1.0
  "RH.propulsion.window.done.init": 0.0
  "RH.propulsion_top.window.done.init": 0.0
  "RH.stance.window.done.init": 0.0
  "LF.liftoff.window.done.init": 0.0
  "LF.swing.window.done.init": 0.0
  "LF.swing_top.window.done.init": 0.0
  "LF.retraction_top.window.done.init": 1.0
  "LF.stance_top.window.done.init": 0.0
  "LF.touchdown.window.done.init": 1.0
  "LF.propulsion.window.done.init": 0.0
  "LF.stance.window.done.init": 0.0
  "RF.liftoff.window.done.init": 0.0
  "RF.swing.window.done.init": 0.0
  "RF.swing_top.window.done.init": 0.0
  "RF.retraction_top.window.done.init": 0.0
  "RF.stance_top.window.done.init": 0.0
  "RF.touchdown.window.done.init": 0.0
  "RF.propulsion.window.done.init": 0.0
  "RF.stance.window.done.init": 0.0
  "LH.abduction": "0.02031395538644605 rad"
  "LH.abduction.speed": "-0.25696327649049244 rad/s"
  "LH.hip": "-0.566785012696172 rad"
  "LH.hip.speed": "-3.7227291753151883 rad/s"
  "LH.knee": "1.2262093432622174 rad"
  "LH.knee.speed": "2.361271010016371 rad/s"
  "LH.ankle": "-1.5867258392003112 rad"
  "LH.ankle.speed": "-0.5476287059259453 rad/s"
  "LH.IP.activation": 0.49999999999999967
  "LH.AB.activation": 9.948622838845074e-22
  "LH.PB.activation": 0.0022204660428450187
  "LH.VL.activation": 5.963050966526049e-21
  "LH.Gas.activation": 2.958595293423407e-22
  "LH.Sol.activation": 3.3122445605673895e-21
  "LH.TA.activation": 0.5509950871107241
  "LH.ABD.activation": 0.527566100265199
  "LH.ADD.activation": 0.5986844690373494
  "LH.foot_still": 0.0
  "RH.abduction": "-0.012542916912327473 rad"
  "RH.abduction.speed": "-0.012711919148454525 rad/s"
  "RH.hip": "0.22408135678495292 rad"
  "RH.hip.speed": "2.435933132976522 rad/s"
  "RH.knee": "0.6884856182055055 rad"
  "RH.knee.speed": "-0.021466889130305367 rad/s"
  "RH.ankle": "-1.2418557680261777 rad"
  "RH.ankle.speed": "2.2759182236422912 rad/s"
  "RH.IP.activation": 0.1375734767665341
  "RH.AB.activation": 0.20000000000000018
  "RH.PB.activation": 4.765035289529782e-25
  "RH.VL.activation": 0.8387169507139264
  "RH.Gas.activation": 0.07276403614149551
  "RH.Sol.activation": 0.5539333513313689
  "RH.TA.activation": 8.112322886393097e-23
  "RH.ABD.activation": 0.5571606581497257
  "RH.ADD.activation": 0.4802728404740997
  "RH.foot_still": 0.0
  "LF.abduction": "-0.020102264966473625 rad"
  "LF.abduction.speed": "-0.1564444927378222 rad/s"
  "LF.shoulder": "0.7113428980576886 rad"
  "LF.shoulder.speed": "3.4064576562983784 rad/s"
  "LF.elbow": "-0.46968797250913774 rad"
  "LF.elbow.speed": "-0.5826491942273222 rad/s"
  "LF.wrist": "-0.6230521868097914 rad"
  "LF.wrist.speed": "0.15911645669107344 rad/s"
  "LF.BC.activation": 0.11929877662987376
  "LF.LD.activation": 0.0499507330307198
  "LF.B.activation": 4.5440232931049697e-14
  "LF.T.activation": 0.3715643809047028
  "LF.WE.activation": 4.5439367251866783e-13
  "LF.ABD.activation": 0.6073750691540494
  "LF.ADD.activation": 0.4843050811956245
  "LF.foot_still": 0.0
  "RF.abduction": "-0.018031412977181898 rad"
  "RF.abduction.speed": "0.2824977544471372 rad/s"
  "RF.shoulder": "-0.27083420971676453 rad"
  "RF.shoulder.speed": "-0.1252464971099104 rad/s"
  "RF.elbow": "-0.23449726824763584 rad"
  "RF.elbow.speed": "4.040127275584912 rad/s"
  "RF.wrist": "-0.2977531943230689 rad"
  "RF.wrist.speed": "-1.0398667402209738 rad/s"
  "RF.BC.activation": 0.39337337983019083
  "RF.LD.activation": 0.05900095980733603
  "RF.B.activation": 0.01987482814963943
  "RF.T.activation": 0.2899540431625607
  "RF.WE.activation": 0.19651327010501088
  "RF.ABD.activation": 0.593209938930494
  "RF.ADD.activation": 0.535862844873275
  "RF.foot_still": 0.0
  "start_height": "0.24814446261620882 m"
  "start_roll": "-0.012835567941367228 rad"
  "start_pitch": "-0.11117569971172998 rad"
  "start_speed": "0.6736352759668917 m/s"
  "start_lateral_speed": "-0.019045346549007327 m/s"
  "start_vertical_speed": "-0.13549048586916618 m/s"
  "start_omega_x": "0.15233361686021774 rad/s"
  "start_omega_y": "-0.12039366292704723 rad/s"
  "start_omega_z": "0.09408070242045254 rad/s"
  "solve_feet": 0.0
