# The whole cat's start state (issue 10): its own walk, written by tools/cat_start.py --walk --a 0.35 --settle 10.0 --scenario cat_rigs:
# cat_rigs stopped at 10.8745 s (LH period 0.801 s; roll -0.53 deg, pitch -6.51 deg, speed 0.689 m/s; paws down: ..RHLF..).
# Regenerate with the same command.
set:
  "LH.npg.extensor.H.xp.init": 0.0
  "LH.npg.extensor.Q.xp.init": 0.0
  "LH.npg.extensor.T1.xp.init": 0.0
  "LH.npg.extensor.T2.xp.init": 0.0
  "LH.npg.extensor.IP.xp.init": 2.709999999999999
  "LH.npg.flexor.H.xp.init": 3.911543962362263
  "LH.npg.flexor.Q.xp.init": 3.9115439623588255
  "LH.npg.flexor.T1.xp.init": 2.4906585530985144
  "LH.npg.flexor.T2.xp.init": 0.0
  "LH.npg.flexor.IP.xp.init": 0.0
  "RH.npg.extensor.H.xp.init": 3.9115439624588135
  "RH.npg.extensor.Q.xp.init": 3.9115439624588104
  "RH.npg.extensor.T1.xp.init": 2.273328857090747
  "RH.npg.extensor.T2.xp.init": 0.0
  "RH.npg.extensor.IP.xp.init": 0.0
  "RH.npg.flexor.H.xp.init": 0.0
  "RH.npg.flexor.Q.xp.init": 0.0
  "RH.npg.flexor.T1.xp.init": 0.0
  "RH.npg.flexor.T2.xp.init": 0.0
  "RH.npg.flexor.IP.xp.init": 2.709999999999999
  "LF.npg.extensor.H.xp.init": 3.9115439624590036
  "LF.npg.extensor.Q.xp.init": 3.9115439624590036
  "LF.npg.extensor.T1.xp.init": 1.6515098797115388
  "LF.npg.extensor.T2.xp.init": 0.0
  "LF.npg.extensor.IP.xp.init": 0.0
  "LF.npg.flexor.H.xp.init": 0.0
  "LF.npg.flexor.Q.xp.init": 0.0
  "LF.npg.flexor.T1.xp.init": 0.0
  "LF.npg.flexor.T2.xp.init": 0.0
  "LF.npg.flexor.IP.xp.init": 2.709999999999999
  "RF.npg.extensor.H.xp.init": 3.8698372925734645
  "RF.npg.extensor.Q.xp.init": 3.836645026414418
  "RF.npg.extensor.T1.xp.init": 0.3684291179575608
  "RF.npg.extensor.T2.xp.init": 0.0
  "RF.npg.extensor.IP.xp.init": 0.0
  "RF.npg.flexor.H.xp.init": 0.0
  "RF.npg.flexor.Q.xp.init": 0.0
  "RF.npg.flexor.T1.xp.init": 0.0
  "RF.npg.flexor.T2.xp.init": 0.0
  "RF.npg.flexor.IP.xp.init": 2.7099775237500756
  "LH.npg.extensor.H.xm.init": 1.0
  "LH.npg.extensor.Q.xm.init": 2.227199678935717e-12
  "LH.npg.extensor.T1.xm.init": 1.0
  "LH.npg.extensor.T2.xm.init": 1.0
  "LH.npg.extensor.IP.xm.init": 1.6409352876714963e-25
  "LH.npg.flexor.H.xm.init": 2.0544871033969084e-13
  "LH.npg.flexor.Q.xm.init": 1.6868050913369166e-32
  "LH.npg.flexor.T1.xm.init": 0.0029002135117129836
  "LH.npg.flexor.T2.xm.init": 1.0
  "LH.npg.flexor.IP.xm.init": 1.0
  "RH.npg.extensor.H.xm.init": 2.1334817529458414e-16
  "RH.npg.extensor.Q.xm.init": 2.4875536951586812e-29
  "RH.npg.extensor.T1.xm.init": 0.027091090571638526
  "RH.npg.extensor.T2.xm.init": 1.0
  "RH.npg.extensor.IP.xm.init": 1.0
  "RH.npg.flexor.H.xm.init": 1.0
  "RH.npg.flexor.Q.xm.init": 2.3561361591603932e-15
  "RH.npg.flexor.T1.xm.init": 1.0
  "RH.npg.flexor.T2.xm.init": 1.0
  "RH.npg.flexor.IP.xm.init": 1.917000321478118e-31
  "LF.npg.extensor.H.xm.init": 1.4639685477788865e-20
  "LF.npg.extensor.Q.xm.init": 6.325519288902843e-29
  "LF.npg.extensor.T1.xm.init": 0.010387079429674402
  "LF.npg.extensor.T2.xm.init": 1.0
  "LF.npg.extensor.IP.xm.init": 1.0
  "LF.npg.flexor.H.xm.init": 1.0
  "LF.npg.flexor.Q.xm.init": 1.5196169842704074e-19
  "LF.npg.flexor.T1.xm.init": 1.0
  "LF.npg.flexor.T2.xm.init": 1.0
  "LF.npg.flexor.IP.xm.init": 8.512184847904544e-40
  "RF.npg.extensor.H.xm.init": 0.002081863040763781
  "RF.npg.extensor.Q.xm.init": 7.0197138592191694e-12
  "RF.npg.extensor.T1.xm.init": 0.5392423682625526
  "RF.npg.extensor.T2.xm.init": 0.10150463333790215
  "RF.npg.extensor.IP.xm.init": 1.0
  "RF.npg.flexor.H.xm.init": 1.0
  "RF.npg.flexor.Q.xm.init": 0.021440344973492783
  "RF.npg.flexor.T1.xm.init": 1.0
  "RF.npg.flexor.T2.xm.init": 1.0
  "RF.npg.flexor.IP.xm.init": 1.718483632065235e-05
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
  "LH.land.clock.t.init": "0.2805000000000002 s"
  "RH.land.clock.t.init": "0.0 s"
  "LF.land.clock.t.init": "0.0 s"
  "RF.land.clock.t.init": "0.0 s"
  "sLH.settled.t.init": "0.0 s"
  "sLH.swing_long.t.init": "0.2805000000000002 s"
  "sLH.swing_land.t.init": "0.2805000000000002 s"
  "sLH.swing_release.t.init": "0.2805000000000002 s"
  "sRH.settled.t.init": "0.3120000000000002 s"
  "sRH.swing_long.t.init": "0.0 s"
  "sRH.swing_land.t.init": "0.0 s"
  "sRH.swing_release.t.init": "0.0 s"
  "sLF.settled.t.init": "0.3020000000000002 s"
  "sLF.swing_long.t.init": "0.0 s"
  "sLF.swing_land.t.init": "0.0 s"
  "sLF.swing_release.t.init": "0.0 s"
  "sRF.settled.t.init": "0.0 s"
  "sRF.swing_long.t.init": "0.0 s"
  "sRF.swing_land.t.init": "0.0 s"
  "sRF.swing_release.t.init": "0.0 s"
  "sLH.loaded.on.init": 0.0
  "sRH.loaded.on.init": 1.0
  "sLF.loaded.on.init": 1.0
  "sRF.loaded.on.init": 0.0
  "lat.LH.bore.on.init": 0.0
  "lat.RH.bore.on.init": 1.0
  "lat.LF.bore.on.init": 1.0
  "lat.RF.bore.on.init": 0.0
  "lat.LH.load.xp.init": -3.0745736233086403
  "lat.LH.hold.xp.init": -0.9999999999999994
  "lat.LH.light.xp.init": 0.9999999999999994
  "lat.LH.fall_in.xp.init": 0.0
  "lat.LH.up.xp.init": -0.03311150454328788
  "lat.LH.down.xp.init": 0.03311150454328788
  "lat.LH.to_l.xp.init": -0.025135384223218617
  "lat.LH.to_r.xp.init": 0.025135384223218617
  "lat.LH.s_abd.xp.init": -0.0479533253030426
  "lat.LH.s_add.xp.init": 0.04795332530304274
  "lat.RH.load.xp.init": 7.291091504572687
  "lat.RH.hold.xp.init": 0.8275977729569612
  "lat.RH.light.xp.init": -0.8275977729569612
  "lat.RH.fall_in.xp.init": 0.0
  "lat.RH.up.xp.init": -0.03311150454328788
  "lat.RH.down.xp.init": 0.03311150454328788
  "lat.RH.to_l.xp.init": -0.025135384223218617
  "lat.RH.to_r.xp.init": 0.025135384223218617
  "lat.RH.s_abd.xp.init": 0.05836703680743081
  "lat.RH.s_add.xp.init": -0.058367036807431154
  "lat.LF.load.xp.init": 8.932590426498106
  "lat.LF.hold.xp.init": 1.1170147796816725
  "lat.LF.light.xp.init": -1.1170147796816725
  "lat.LF.fall_in.xp.init": 0.0
  "lat.LF.up.xp.init": -0.03311150454328788
  "lat.LF.down.xp.init": 0.03311150454328788
  "lat.LF.to_l.xp.init": -0.025135384223218617
  "lat.LF.to_r.xp.init": 0.025135384223218617
  "lat.LF.s_abd.xp.init": 0.154658925331241
  "lat.LF.s_add.xp.init": -0.15465892533124045
  "lat.RF.load.xp.init": -3.0745736233086403
  "lat.RF.hold.xp.init": -0.9999999999999994
  "lat.RF.light.xp.init": 0.9999999999999994
  "lat.RF.fall_in.xp.init": 0.0
  "lat.RF.up.xp.init": -0.03311150454328788
  "lat.RF.down.xp.init": 0.03311150454328788
  "lat.RF.to_l.xp.init": -0.025135384223218617
  "lat.RF.to_r.xp.init": 0.025135384223218617
  "lat.RF.s_abd.xp.init": 0.045073264795612154
  "lat.RF.s_add.xp.init": -0.045073264795611905
  "pitch.LH.s.xp.init": 0.2399082397226866
  "pitch.RH.s.xp.init": 0.2399082397226866
  "pitch.LF.s.xp.init": -0.2399082397226866
  "pitch.RF.s.xp.init": -0.2399082397226866
  "place.LH.fast.xp.init": -0.31497256571792065
  "place.RH.fast.xp.init": -0.31497256571792065
  "place.LF.fast.xp.init": -0.31497256571792065
  "place.RF.fast.xp.init": -0.31497256571792065
  "LH.npg.extensor.PF.xp.init": 0.1846239963850737
  "LH.npg.extensor.NF.xp.init": -4.898101889111214
  "LH.npg.flexor.PF.xp.init": 1.2616968409285114
  "LH.npg.flexor.NF.xp.init": 0.9532126362859552
  "RH.npg.extensor.PF.xp.init": 1.8030535862913872
  "RH.npg.extensor.NF.xp.init": 3.834076153886562
  "RH.npg.flexor.PF.xp.init": -0.7240050594197195
  "RH.npg.flexor.NF.xp.init": 8.89602023767888
  "LF.npg.extensor.PF.xp.init": 0.8696652939423694
  "LF.npg.extensor.NF.xp.init": 14.546197832353355
  "LF.npg.flexor.PF.xp.init": -0.4395654017238152
  "LF.npg.flexor.NF.xp.init": 7.758261606895261
  "RF.npg.extensor.PF.xp.init": -0.6912844944845306
  "RF.npg.extensor.NF.xp.init": -2.728609001337015
  "RF.npg.flexor.PF.xp.init": 2.3353999419040834
  "RF.npg.flexor.NF.xp.init": -3.3415997676163287
  "LH.swing.fb1.SN.xp.init": 0.24102085614999952
  "LH.swing.fb2.SN.xp.init": 0.05479604915201268
  "LH.touchdown.fb1.SN.xp.init": 0.05479604915201268
  "LH.propulsion.fb1.SN.xp.init": 1.057576103917428
  "LH.stance.fb1.SN.xp.init": 0.05272683015269329
  "LH.stance.fb2.SN.xp.init": 0.0010189811088878778
  "LH.stance.fb3.SN.xp.init": 0.2232532094766059
  "LH.stance.fb4.SN.xp.init": 1.1217657194950195
  "LH.stance.fb5.SN.xp.init": 0.07384959855402948
  "LH.stance.fb6.SN.xp.init": 0.07384959855402948
  "LH.stance.fb7.SN.xp.init": 0.07384959855402948
  "RH.swing.fb1.SN.xp.init": 0.4096461753421087
  "RH.swing.fb2.SN.xp.init": -0.09041309070331097
  "RH.touchdown.fb1.SN.xp.init": -0.09041309070331097
  "RH.propulsion.fb1.SN.xp.init": -1.6337815785644745
  "RH.stance.fb1.SN.xp.init": 0.17343675302707992
  "RH.stance.fb2.SN.xp.init": 0.08834076153886562
  "RH.stance.fb3.SN.xp.init": 0.14405045639189046
  "RH.stance.fb4.SN.xp.init": -0.993167703824135
  "RH.stance.fb5.SN.xp.init": 0.721221434516555
  "RH.stance.fb6.SN.xp.init": 0.721221434516555
  "RH.stance.fb7.SN.xp.init": 0.721221434516555
  "LF.swing.fb1.SN.xp.init": -0.23791308034476305
  "LF.swing.fb2.SN.xp.init": -0.23791308034476305
  "LF.swing.fb3.SN.xp.init": -0.23791308034476305
  "LF.swing.fb4.SN.xp.init": -0.23791308034476305
  "LF.swing.fb5.SN.xp.init": -2.0859701558071193
  "LF.touchdown.fb1.SN.xp.init": -2.0859701558071193
  "LF.stance.fb1.SN.xp.init": 0.11089958818271067
  "LF.stance.fb2.SN.xp.init": 0.11089958818271067
  "LF.stance.fb3.SN.xp.init": 0.11089958818271067
  "LF.stance.fb4.SN.xp.init": 0.058638593497060056
  "RF.swing.fb1.SN.xp.init": 0.3170799883808166
  "RF.swing.fb2.SN.xp.init": 0.3170799883808166
  "RF.swing.fb3.SN.xp.init": 0.3170799883808166
  "RF.swing.fb4.SN.xp.init": 0.3170799883808166
  "RF.swing.fb5.SN.xp.init": 1.150791227069852
  "RF.touchdown.fb1.SN.xp.init": 1.150791227069852
  "RF.stance.fb1.SN.xp.init": -0.3573853483453593
  "RF.stance.fb2.SN.xp.init": -0.3573853483453593
  "RF.stance.fb3.SN.xp.init": -0.3573853483453593
  "RF.stance.fb4.SN.xp.init": 0.006814172995988957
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
  "place.LH.fast.xm.init": 0.0
  "place.RH.fast.xm.init": 0.0
  "place.LF.fast.xm.init": 0.0
  "place.RF.fast.xm.init": 0.0
  "LH.npg.extensor.PF.xm.init": 1.0
  "LH.npg.extensor.NF.xm.init": 0.0
  "LH.npg.flexor.PF.xm.init": 7.399347068329075e-25
  "LH.npg.flexor.NF.xm.init": 0.0
  "RH.npg.extensor.PF.xm.init": 8.176631279454943e-31
  "RH.npg.extensor.NF.xm.init": 0.0
  "RH.npg.flexor.PF.xm.init": 1.0
  "RH.npg.flexor.NF.xm.init": 0.0
  "LF.npg.extensor.PF.xm.init": 3.8097432881285454e-39
  "LF.npg.extensor.NF.xm.init": 0.0
  "LF.npg.flexor.PF.xm.init": 1.0
  "LF.npg.flexor.NF.xm.init": 0.0
  "RF.npg.extensor.PF.xm.init": 7.584634143813229e-05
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
  "LH.liftoff.window.t.init": "0.2805000000000002 s"
  "LH.swing.window.t.init": "0.2805000000000002 s"
  "LH.swing_drive.window.t.init": "0.2805000000000002 s"
  "LH.touchdown.window.t.init": "0.0 s"
  "LH.retraction.window.t.init": "0.0 s"
  "LH.retraction_top.window.t.init": "0.0 s"
  "LH.propulsion.window.t.init": "0.0 s"
  "LH.propulsion_top.window.t.init": "0.0 s"
  "LH.stance.window.t.init": "0.0 s"
  "RH.liftoff.window.t.init": "0.0 s"
  "RH.swing.window.t.init": "0.0 s"
  "RH.swing_drive.window.t.init": "0.0 s"
  "RH.touchdown.window.t.init": "0.34900000000000025 s"
  "RH.retraction.window.t.init": "0.34900000000000025 s"
  "RH.retraction_top.window.t.init": "0.34900000000000025 s"
  "RH.propulsion.window.t.init": "0.34900000000000025 s"
  "RH.propulsion_top.window.t.init": "0.34900000000000025 s"
  "RH.stance.window.t.init": "0.34900000000000025 s"
  "LF.liftoff.window.t.init": "0.0 s"
  "LF.swing.window.t.init": "0.0 s"
  "LF.swing_top.window.t.init": "0.0 s"
  "LF.retraction_top.window.t.init": "0.44500000000000034 s"
  "LF.stance_top.window.t.init": "0.44500000000000034 s"
  "LF.touchdown.window.t.init": "0.44500000000000034 s"
  "LF.propulsion.window.t.init": "0.44500000000000034 s"
  "LF.stance.window.t.init": "0.44500000000000034 s"
  "RF.liftoff.window.t.init": "0.0 s"
  "RF.swing.window.t.init": "0.0 s"
  "RF.swing_top.window.t.init": "0.0 s"
  "RF.retraction_top.window.t.init": "0.05000000000000004 s"
  "RF.stance_top.window.t.init": "0.05000000000000004 s"
  "RF.touchdown.window.t.init": "0.05000000000000004 s"
  "RF.propulsion.window.t.init": "0.05000000000000004 s"
  "RF.stance.window.t.init": "0.05000000000000004 s"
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
  "LH.abduction": "0.008467136312272097 rad"
  "LH.abduction.speed": "-0.13580125527902484 rad/s"
  "LH.hip": "-0.5981840120369231 rad"
  "LH.hip.speed": "-3.676766213855927 rad/s"
  "LH.knee": "1.2436430155659925 rad"
  "LH.knee.speed": "2.302343646855051 rad/s"
  "LH.ankle": "-1.5906240072440019 rad"
  "LH.ankle.speed": "-0.5385105682967876 rad/s"
  "LH.IP.activation": 0.49999999999999967
  "LH.AB.activation": 2.8503281654819582e-22
  "LH.PB.activation": 0.0021817165736918672
  "LH.VL.activation": 1.2588817372722982e-21
  "LH.Gas.activation": 8.416731142655173e-23
  "LH.Sol.activation": 9.466558364402599e-22
  "LH.TA.activation": 0.549309872842772
  "LH.ABD.activation": 0.4908944633943295
  "LH.ADD.activation": 0.526093759177533
  "LH.foot_still": 0.0
  "RH.abduction": "-0.008793070185882046 rad"
  "RH.abduction.speed": "0.05544065878366359 rad/s"
  "RH.hip": "0.25026071602885214 rad"
  "RH.hip.speed": "2.456515874942793 rad/s"
  "RH.knee": "0.6883026838531031 rad"
  "RH.knee.speed": "-0.03922075545517156 rad/s"
  "RH.ankle": "-1.2167475092052296 rad"
  "RH.ankle.speed": "2.4739576533755816 rad/s"
  "RH.IP.activation": 0.141620409044221
  "RH.AB.activation": 0.20000000000000018
  "RH.PB.activation": 7.483326256926265e-26
  "RH.VL.activation": 0.8428845837422458
  "RH.Gas.activation": 0.07251046682538455
  "RH.Sol.activation": 0.5631200392806677
  "RH.TA.activation": 1.3010247208147257e-23
  "RH.ABD.activation": 0.5297010832886773
  "RH.ADD.activation": 0.47003151941364396
  "RH.foot_still": 0.0
  "LF.abduction": "-0.01858717901840111 rad"
  "LF.abduction.speed": "-0.08677144386297102 rad/s"
  "LF.shoulder": "0.7377033500222048 rad"
  "LF.shoulder.speed": "3.5865626526522894 rad/s"
  "LF.elbow": "-0.4744401313878147 rad"
  "LF.elbow.speed": "-0.6754135980177352 rad/s"
  "LF.wrist": "-0.6220769275849252 rad"
  "LF.wrist.speed": "0.09394452876605897 rad/s"
  "LF.BC.activation": 0.1364505185017308
  "LF.LD.activation": 0.027103735917969465
  "LF.B.activation": 3.218743794307745e-14
  "LF.T.activation": 0.37672576083834425
  "LF.WE.activation": 3.218717137146366e-13
  "LF.ABD.activation": 0.616498727409539
  "LF.ADD.activation": 0.470037061145827
  "LF.foot_still": 0.0
  "RF.abduction": "-0.0077861377376300086 rad"
  "RF.abduction.speed": "0.11734790536450733 rad/s"
  "RF.shoulder": "-0.26586452110212305 rad"
  "RF.shoulder.speed": "0.2934924948306047 rad/s"
  "RF.elbow": "-0.23226239310074837 rad"
  "RF.elbow.speed": "3.3341052992669447 rad/s"
  "RF.wrist": "-0.3121662054381475 rad"
  "RF.wrist.speed": "-0.96904987258608 rad/s"
  "RF.BC.activation": 0.3951856465017856
  "RF.LD.activation": 0.05927465945103692
  "RF.B.activation": 0.01990950398541877
  "RF.T.activation": 0.2488027985403559
  "RF.WE.activation": 0.19746580267854474
  "RF.ABD.activation": 0.5275594884025964
  "RF.ADD.activation": 0.4938392014475347
  "RF.foot_still": 0.0
  "start_height": "0.24657857292035415 m"
  "start_roll": "-0.009250604661188535 rad"
  "start_pitch": "-0.11354791202496416 rad"
  "start_speed": "0.6890046810685946 m/s"
  "start_lateral_speed": "-0.005429365022462999 m/s"
  "start_vertical_speed": "-0.15705746567112594 m/s"
  "start_omega_x": "0.07586179166002043 rad/s"
  "start_omega_y": "-0.13329994695590766 rad/s"
  "start_omega_z": "0.0006644207753426956 rad/s"
  "solve_feet": 0.0
