# The whole cat's start state (issue 10), written by tools/cat_start.py --a 0.35 --off 0.5 --settle 4.0:
# hindlegs stopped at 4.9710 s (LH period 0.866 s), forelegs at 4.8940 s (LF period 0.675 s). Regenerate with the same command.
set:
  "LH.npg.extensor.H.xp.init": 0.0
  "LH.npg.extensor.Q.xp.init": 0.0
  "LH.npg.extensor.T1.xp.init": 0.0
  "LH.npg.extensor.T2.xp.init": 0.0
  "LH.npg.extensor.IP.xp.init": 2.709999999999999
  "LH.npg.flexor.H.xp.init": 3.911543962446288
  "LH.npg.flexor.Q.xp.init": 3.911543962445922
  "LH.npg.flexor.T1.xp.init": 2.625941037704391
  "LH.npg.flexor.T2.xp.init": 1.5687396982859152
  "LH.npg.flexor.IP.xp.init": 0.0
  "RH.npg.extensor.H.xp.init": 3.9115439624590036
  "RH.npg.extensor.Q.xp.init": 3.9115439624590036
  "RH.npg.extensor.T1.xp.init": 2.289094636389782
  "RH.npg.extensor.T2.xp.init": 0.0
  "RH.npg.extensor.IP.xp.init": 0.0
  "RH.npg.flexor.H.xp.init": 0.0
  "RH.npg.flexor.Q.xp.init": 0.0
  "RH.npg.flexor.T1.xp.init": 0.0
  "RH.npg.flexor.T2.xp.init": 0.0
  "RH.npg.flexor.IP.xp.init": 2.709999999999999
  "LH.npg.extensor.H.xm.init": 1.0
  "LH.npg.extensor.Q.xm.init": 2.3631853459054155e-13
  "LH.npg.extensor.T1.xm.init": 1.0
  "LH.npg.extensor.T2.xm.init": 1.0
  "LH.npg.extensor.IP.xm.init": 1.815904042655645e-27
  "LH.npg.flexor.H.xm.init": 2.1737490701473836e-14
  "LH.npg.flexor.Q.xm.init": 8.479391254287248e-37
  "LH.npg.flexor.T1.xm.init": 0.0018506700634537067
  "LH.npg.flexor.T2.xm.init": 0.8497464550448313
  "LH.npg.flexor.IP.xm.init": 1.0
  "RH.npg.extensor.H.xm.init": 7.094852495762e-19
  "RH.npg.extensor.Q.xm.init": 6.361567900522209e-32
  "RH.npg.extensor.T1.xm.init": 0.015311160327039114
  "RH.npg.extensor.T2.xm.init": 1.0
  "RH.npg.extensor.IP.xm.init": 1.0
  "RH.npg.flexor.H.xm.init": 1.0
  "RH.npg.flexor.Q.xm.init": 7.858616422126463e-18
  "RH.npg.flexor.T1.xm.init": 1.0
  "RH.npg.flexor.T2.xm.init": 1.0
  "RH.npg.flexor.IP.xm.init": 2.1465081854289563e-36
  "LH.pfcm.P.y.init": 0.0
  "LH.pfcm.S.y.init": 0.0
  "LH.pfcm.T.y.init": 0.0
  "RH.pfcm.P.y.init": 0.0
  "RH.pfcm.S.y.init": 0.0
  "RH.pfcm.T.y.init": 0.0
  "LH.pfcm.R.y.init": 0.0
  "RH.pfcm.R.y.init": 0.0
  "LH.pfcm.X.y.init": 0.0
  "RH.pfcm.X.y.init": 0.0
  "LH.land.clock.t.init": "0.3030000000000002 s"
  "RH.land.clock.t.init": "0.0 s"
  "LH.npg.extensor.PF.xp.init": 0.06258688500019008
  "LH.npg.extensor.NF.xp.init": -4.899192168835271
  "LH.npg.flexor.PF.xp.init": 1.4114279911134262
  "LH.npg.flexor.NF.xp.init": 0.35428803554629645
  "RH.npg.extensor.PF.xp.init": 1.7776845170878492
  "RH.npg.extensor.NF.xp.init": 4.248636004575212
  "RH.npg.flexor.PF.xp.init": -0.6928789546810838
  "RH.npg.flexor.NF.xp.init": 8.771515818724335
  "LH.swing.fb1.SN.xp.init": 0.22597875047027566
  "LH.swing.fb2.SN.xp.init": 0.060018031919436714
  "LH.touchdown.fb1.SN.xp.init": 0.060018031919436714
  "LH.propulsion.fb1.SN.xp.init": 1.120608530838498
  "LH.stance.fb1.SN.xp.init": 0.05307205243156838
  "LH.stance.fb2.SN.xp.init": 0.0010080783116472687
  "LH.stance.fb3.SN.xp.init": 0.2215397671475
  "LH.stance.fb4.SN.xp.init": 1.2641714455076842
  "LH.stance.fb5.SN.xp.init": 0.025034754000076015
  "LH.stance.fb6.SN.xp.init": 0.025034754000076015
  "LH.stance.fb7.SN.xp.init": 0.025034754000076015
  "RH.swing.fb1.SN.xp.init": 0.4054751719891389
  "RH.swing.fb2.SN.xp.init": -0.09403295196731551
  "RH.touchdown.fb1.SN.xp.init": -0.09403295196731551
  "RH.propulsion.fb1.SN.xp.init": -1.6254144672610547
  "RH.stance.fb1.SN.xp.init": 0.18782051292313776
  "RH.stance.fb2.SN.xp.init": 0.09248636004575211
  "RH.stance.fb3.SN.xp.init": 0.14208170922328514
  "RH.stance.fb4.SN.xp.init": -0.97122330080135
  "RH.stance.fb5.SN.xp.init": 0.7110738068351398
  "RH.stance.fb6.SN.xp.init": 0.7110738068351398
  "RH.stance.fb7.SN.xp.init": 0.7110738068351398
  "LH.npg.extensor.PF.xm.init": 1.0
  "LH.npg.extensor.NF.xm.init": 0.0
  "LH.npg.flexor.PF.xm.init": 8.220137361940852e-27
  "LH.npg.flexor.NF.xm.init": 0.0
  "RH.npg.extensor.PF.xm.init": 9.115457917019731e-36
  "RH.npg.extensor.NF.xm.init": 0.0
  "RH.npg.flexor.PF.xm.init": 1.0
  "RH.npg.flexor.NF.xm.init": 0.0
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
  "LH.liftoff.window.t.init": "0.3030000000000002 s"
  "LH.swing.window.t.init": "0.3030000000000002 s"
  "LH.swing_drive.window.t.init": "0.3030000000000002 s"
  "LH.touchdown.window.t.init": "0.0 s"
  "LH.retraction.window.t.init": "0.0 s"
  "LH.retraction_top.window.t.init": "0.0 s"
  "LH.propulsion.window.t.init": "0.0 s"
  "LH.propulsion_top.window.t.init": "0.0 s"
  "LH.stance.window.t.init": "0.0 s"
  "RH.liftoff.window.t.init": "0.0 s"
  "RH.swing.window.t.init": "0.0 s"
  "RH.swing_drive.window.t.init": "0.0 s"
  "RH.touchdown.window.t.init": "0.4060000000000003 s"
  "RH.retraction.window.t.init": "0.4060000000000003 s"
  "RH.retraction_top.window.t.init": "0.4060000000000003 s"
  "RH.propulsion.window.t.init": "0.4060000000000003 s"
  "RH.propulsion_top.window.t.init": "0.4060000000000003 s"
  "RH.stance.window.t.init": "0.4060000000000003 s"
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
  "LH.hip": "-0.6573574799485875 rad"
  "LH.hip.speed": "-3.544842498107281 rad/s"
  "LH.knee": "1.277785403917201 rad"
  "LH.knee.speed": "2.0153363669884214 rad/s"
  "LH.ankle": "-1.5986649405612556 rad"
  "LH.ankle.speed": "-0.47912279991742124 rad/s"
  "RH.hip": "0.2364418523461625 rad"
  "RH.hip.speed": "2.547494432923772 rad/s"
  "RH.knee": "0.6942277370414145 rad"
  "RH.knee.speed": "0.011060867648031936 rad/s"
  "RH.ankle": "-1.1742961994571697 rad"
  "RH.ankle.speed": "2.00238101541321 rad/s"
  "LF.npg.extensor.H.xp.init": 3.9115439624589574
  "LF.npg.extensor.Q.xp.init": 3.9115439624589565
  "LF.npg.extensor.T1.xp.init": 1.6061895349882465
  "LF.npg.extensor.T2.xp.init": 0.0
  "LF.npg.extensor.IP.xp.init": 0.0
  "LF.npg.flexor.H.xp.init": 0.0
  "LF.npg.flexor.Q.xp.init": 0.0
  "LF.npg.flexor.T1.xp.init": 0.0
  "LF.npg.flexor.T2.xp.init": 0.0
  "LF.npg.flexor.IP.xp.init": 2.709999999999999
  "RF.npg.extensor.H.xp.init": 0.0
  "RF.npg.extensor.Q.xp.init": 0.0
  "RF.npg.extensor.T1.xp.init": 0.0
  "RF.npg.extensor.T2.xp.init": 0.0
  "RF.npg.extensor.IP.xp.init": 2.709999999999999
  "RF.npg.flexor.H.xp.init": 3.911415645405341
  "RF.npg.flexor.Q.xp.init": 3.911415644497925
  "RF.npg.flexor.T1.xp.init": 2.2495760644221137
  "RF.npg.flexor.T2.xp.init": 1.3390380609180452
  "RF.npg.flexor.IP.xp.init": 0.0
  "LF.npg.extensor.H.xm.init": 4.491570037997294e-17
  "LF.npg.extensor.Q.xm.init": 3.69297525133403e-25
  "LF.npg.extensor.T1.xm.init": 0.02318298725989419
  "LF.npg.extensor.T2.xm.init": 1.0
  "LF.npg.extensor.IP.xm.init": 1.0
  "LF.npg.flexor.H.xm.init": 1.0
  "LF.npg.flexor.Q.xm.init": 4.618449700135859e-16
  "LF.npg.flexor.T1.xm.init": 1.0
  "LF.npg.flexor.T2.xm.init": 1.0
  "LF.npg.flexor.IP.xm.init": 8.043358568222806e-33
  "RF.npg.extensor.H.xm.init": 1.0
  "RF.npg.extensor.Q.xm.init": 6.126652699353578e-10
  "RF.npg.extensor.T1.xm.init": 1.0
  "RF.npg.extensor.T2.xm.init": 1.0
  "RF.npg.extensor.IP.xm.init": 1.5693491913874668e-20
  "RF.npg.flexor.H.xm.init": 0.005994078749943584
  "RF.npg.flexor.Q.xm.init": 0.008991118034169493
  "RF.npg.flexor.T1.xm.init": 0.009041201550529801
  "RF.npg.flexor.T2.xm.init": 0.6099038807955857
  "RF.npg.flexor.IP.xm.init": 1.0
  "LF.pfcm.P.y.init": 0.0
  "LF.pfcm.S.y.init": 0.0
  "LF.pfcm.T.y.init": 0.0
  "RF.pfcm.P.y.init": 0.0
  "RF.pfcm.S.y.init": 0.0
  "RF.pfcm.T.y.init": 0.0
  "LF.pfcm.R.y.init": 0.0
  "RF.pfcm.R.y.init": 0.0
  "LF.pfcm.X.y.init": 0.0
  "RF.pfcm.X.y.init": 0.0
  "LF.land.clock.t.init": "0.0 s"
  "RF.land.clock.t.init": "0.22350000000000017 s"
  "LF.npg.extensor.PF.xp.init": 0.8195665990156706
  "LF.npg.extensor.NF.xp.init": 13.430683348438285
  "LF.npg.flexor.PF.xp.init": -0.35050286863447117
  "LF.npg.flexor.NF.xp.init": 7.402011474537883
  "RF.npg.extensor.PF.xp.init": -0.23712679454892752
  "RF.npg.extensor.NF.xp.init": 2.748943105428783
  "RF.npg.flexor.PF.xp.init": 1.528024914720704
  "RF.npg.flexor.NF.xp.init": -0.1120996588828156
  "LF.swing.fb1.SN.xp.init": -0.2201005737268943
  "LF.swing.fb2.SN.xp.init": -0.2201005737268943
  "LF.swing.fb3.SN.xp.init": -0.2201005737268943
  "LF.swing.fb4.SN.xp.init": -0.2201005737268943
  "LF.swing.fb5.SN.xp.init": -1.9116161068601412
  "LF.touchdown.fb1.SN.xp.init": -1.9116161068601412
  "LF.stance.fb1.SN.xp.init": 0.0958699797047011
  "LF.stance.fb2.SN.xp.init": 0.0958699797047011
  "LF.stance.fb3.SN.xp.init": 0.0958699797047011
  "LF.stance.fb4.SN.xp.init": 0.05529205004531486
  "RF.swing.fb1.SN.xp.init": 0.15560498294414082
  "RF.swing.fb2.SN.xp.init": 0.15560498294414082
  "RF.swing.fb3.SN.xp.init": 0.15560498294414082
  "RF.swing.fb4.SN.xp.init": 0.15560498294414082
  "RF.swing.fb5.SN.xp.init": 1.0863830638176188
  "RF.touchdown.fb1.SN.xp.init": 1.0863830638176188
  "RF.stance.fb1.SN.xp.init": -0.22113803836467838
  "RF.stance.fb2.SN.xp.init": -0.22113803836467838
  "RF.stance.fb3.SN.xp.init": -0.22113803836467838
  "RF.stance.fb4.SN.xp.init": 0.023246829316286355
  "LF.npg.extensor.PF.xm.init": 3.5639359681114763e-32
  "LF.npg.extensor.NF.xm.init": 0.0
  "LF.npg.flexor.PF.xm.init": 1.0
  "LF.npg.flexor.NF.xm.init": 0.0
  "RF.npg.extensor.PF.xm.init": 1.0
  "RF.npg.extensor.NF.xm.init": 0.0
  "RF.npg.flexor.PF.xm.init": 6.707831870257636e-20
  "RF.npg.flexor.NF.xm.init": 0.0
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
  "LF.liftoff.window.t.init": "0.0 s"
  "LF.swing.window.t.init": "0.0 s"
  "LF.swing_top.window.t.init": "0.0 s"
  "LF.retraction_top.window.t.init": "0.36500000000000027 s"
  "LF.stance_top.window.t.init": "0.36500000000000027 s"
  "LF.touchdown.window.t.init": "0.36500000000000027 s"
  "LF.propulsion.window.t.init": "0.36500000000000027 s"
  "LF.stance.window.t.init": "0.36500000000000027 s"
  "RF.liftoff.window.t.init": "0.22350000000000017 s"
  "RF.swing.window.t.init": "0.22350000000000017 s"
  "RF.swing_top.window.t.init": "0.22350000000000017 s"
  "RF.retraction_top.window.t.init": "0.0 s"
  "RF.stance_top.window.t.init": "0.0 s"
  "RF.touchdown.window.t.init": "0.0 s"
  "RF.propulsion.window.t.init": "0.0 s"
  "RF.stance.window.t.init": "0.0 s"
  "LF.liftoff.window.open.init": 0.0
  "LF.swing.window.open.init": 0.0
  "LF.swing_top.window.open.init": 0.0
  "LF.retraction_top.window.open.init": 0.0
  "LF.stance_top.window.open.init": 1.0
  "LF.touchdown.window.open.init": 0.0
  "LF.propulsion.window.open.init": 1.0
  "LF.stance.window.open.init": 1.0
  "RF.liftoff.window.open.init": 0.0
  "RF.swing.window.open.init": 1.0
  "RF.swing_top.window.open.init": 1.0
  "RF.retraction_top.window.open.init": 0.0
  "RF.stance_top.window.open.init": 0.0
  "RF.touchdown.window.open.init": 0.0
  "RF.propulsion.window.open.init": 0.0
  "RF.stance.window.open.init": 0.0
  "LF.liftoff.window.done.init": 0.0
  "LF.swing.window.done.init": 0.0
  "LF.swing_top.window.done.init": 0.0
  "LF.retraction_top.window.done.init": 1.0
  "LF.stance_top.window.done.init": 0.0
  "LF.touchdown.window.done.init": 1.0
  "LF.propulsion.window.done.init": 0.0
  "LF.stance.window.done.init": 0.0
  "RF.liftoff.window.done.init": 1.0
  "RF.swing.window.done.init": 0.0
  "RF.swing_top.window.done.init": 0.0
  "RF.retraction_top.window.done.init": 0.0
  "RF.stance_top.window.done.init": 0.0
  "RF.touchdown.window.done.init": 0.0
  "RF.propulsion.window.done.init": 0.0
  "RF.stance.window.done.init": 0.0
  "LF.shoulder": "0.7007879528967796 rad"
  "LF.shoulder.speed": "2.76366181267057 rad/s"
  "LF.elbow": "-0.4645443100070467 rad"
  "LF.elbow.speed": "-0.4038224228728464 rad/s"
  "LF.wrist": "-0.6200890560440557 rad"
  "LF.wrist.speed": "0.22476024829956032 rad/s"
  "RF.shoulder": "-0.01142128176457392 rad"
  "RF.shoulder.speed": "-7.049782166927946 rad/s"
  "RF.elbow": "-0.7519616597588299 rad"
  "RF.elbow.speed": "6.415272859511921 rad/s"
  "RF.wrist": "-0.19597581668948963 rad"
  "RF.wrist.speed": "-1.8903585648568353 rad/s"
  "start_pitch": "-0.08554328053241009 rad"
  "start_height": "0.2486115271888371 m"
  "start_speed": "0.6112418976077563 m/s"
  "solve_feet": 0.0
  "body.girdles.hip.pitch": "0.06572079912295395 rad"
  "body.girdles.shoulder.pitch": "0.003374189737478245 rad"
