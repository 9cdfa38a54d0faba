# Reference T-tail DSM calibrated to the paper's published numbers (issue 6): written by
# `tdesign run studies/dsm_calibration.yaml` (its calibrated_model.yaml) from the representative
# model with explicit spar sections, studies/models/dsm_ttail_sections.yaml.  Geometry,
# units, attachment points and actuator stations are the representative ones of
# dsm_ttail.yaml (see its header: the DSM's dimensions are not published); the section
# properties, masses, inertias, CG offsets and the elevator actuator are calibrated.
# What it meets (tests/test_reference_model.py pins it):
#   * all 15 natural frequencies of the paper's Tables 1-3 ("Theory") within 5 % (worst 3.6 %),
#     in the same order and with the same symmetric/antisymmetric description;
#   * the static vertical tip displacement of the stabilizer at phi_st = 12 deg, 25.5 m/s,
#     alpha = 0: 216 mm (the paper's 216 mm).
# It has two antisymmetric modes the paper does not list below its 11.8 Hz (10.5 Hz elevator
# rotation, 11.6 Hz stabilizer in-plane with fin torsion).
name: dsm_ttail_calibrated
description: reference T-tail DSM calibrated to the paper's Tables 1-3 and its 216 mm static deflection
reference:
  area_m2: 1.7
  chord_m: 0.55
  span_m: 2.2
  moment_point_m:
  - -1.0
  - 1.0
  - 0.0
surfaces:
- name: fin
  sections:
  - leading_edge_m:
    - 0.0
    - 0.0
    - 0.0
    chord_m: 1.0
  - leading_edge_m:
    - -0.7002
    - 1.0
    - 0.0
    chord_m: 0.6
  panels:
    chordwise: 6
    spanwise: 10
    spanwise_spacing: uniform
  controls:
  - name: rudder
    hinge_chord_fraction: 0.7
    span_start: 0.1
    span_end: 0.9
- name: stabilizer
  mirror: true
  sections:
  - leading_edge_m:
    - -0.75
    - 1.0
    - 0.0
    chord_m: 0.55
  - leading_edge_m:
    - -1.3851
    - 1.0
    - 1.1
    chord_m: 0.2475
  panels:
    chordwise: 6
    spanwise: 10
    spanwise_spacing: uniform
  controls:
  - name: elevator
    hinge_chord_fraction: 0.7
    span_start: 0.0
    span_end: 1.0
  setting:
    pivot_m:
    - -0.94
    - 1.0
    - 0.0
    axis:
    - 0.0
    - 0.0
    - 1.0
    angle_deg: 0.0
structure:
  materials:
    aluminium:
      youngs_modulus_pa: 70000000000.0
      shear_modulus_pa: 26500000000.0
      density_kgpm3: 2700.0
  root:
    unit: fin
    node: 0
  units:
  - name: fin
    surface: fin
    root_m:
    - -0.4
    - 0.0
    - 0.0
    tip_m:
    - -0.94
    - 1.0
    - 0.0
    chord_axis:
    - -1.0
    - 0.0
    - 0.0
    elements: 10
    spar:
    - EI_flap_Nm2: 125.27373944049911
      EI_chord_Nm2: 439.3168464360682
      GJ_Nm2: 231.44667487515062
      EA_N: 37107766.38511873
      mass_per_length_kgpm: 0.29686213108094983
      polar_inertia_per_length_kgm: 3.7107766385118726e-05
      elements: 2
    - EI_flap_Nm2: 108.53676210634336
      EI_chord_Nm2: 380.7412669112591
      GJ_Nm2: 200.60734073931798
      EA_N: 37107766.38511873
      mass_per_length_kgpm: 0.29686213108094983
      polar_inertia_per_length_kgm: 3.7107766385118726e-05
      elements: 2
    - EI_flap_Nm2: 433.85355469021306
      EI_chord_Nm2: 322.16568738645003
      GJ_Nm2: 169.76800660348533
      EA_N: 37107766.38511873
      mass_per_length_kgpm: 0.29686213108094983
      polar_inertia_per_length_kgm: 3.7107766385118726e-05
      elements: 2
    - EI_flap_Nm2: 355.01616589507717
      EI_chord_Nm2: 263.5901078616409
      GJ_Nm2: 138.9286724676527
      EA_N: 37107766.38511873
      mass_per_length_kgpm: 0.29686213108094983
      polar_inertia_per_length_kgm: 3.7107766385118726e-05
      elements: 2
    - EI_flap_Nm2: 276.0796105731549
      EI_chord_Nm2: 205.01452833683183
      GJ_Nm2: 107.98822576088284
      EA_N: 37107766.38511873
      mass_per_length_kgpm: 0.29686213108094983
      polar_inertia_per_length_kgm: 3.7107766385118726e-05
      elements: 2
    rigid_sections:
    - node: 0
      mass_kg: 0.3197144718557709
      cg_offset_m:
      - -0.05
      - 0
      - 0
      inertia_kgm2:
      - 6.660801657465262e-05
      - 0.02664120277858022
      - 0.026711337573409124
    - node: 1
      mass_kg: 0.6394289437115418
      cg_offset_m:
      - -0.048
      - 0
      - 0
      inertia_kgm2:
      - 0.0005329242481356457
      - 0.04911439489304258
      - 0.04964541548246144
    - node: 2
      mass_kg: 0.6394289437115418
      cg_offset_m:
      - -0.046
      - 0
      - 0
      inertia_kgm2:
      - 0.0005329242481356457
      - 0.0451066923313908
      - 0.04563771292080967
    - node: 3
      mass_kg: 0.6394289437115418
      cg_offset_m:
      - -0.044
      - 0
      - 0
      inertia_kgm2:
      - 0.0005329242481356457
      - 0.04126931712860922
      - 0.04180033771802808
    - node: 4
      mass_kg: 0.6394289437115418
      cg_offset_m:
      - -0.042
      - 0
      - 0
      inertia_kgm2:
      - 0.0005329242481356457
      - 0.03760226928469784
      - 0.038133289874116696
    - node: 5
      mass_kg: 0.6394289437115418
      cg_offset_m:
      - -0.04
      - 0
      - 0
      inertia_kgm2:
      - 0.0005329242481356457
      - 0.03410554879965666
      - 0.03463656938907552
    - node: 6
      mass_kg: 0.6394289437115418
      cg_offset_m:
      - -0.038
      - 0
      - 0
      inertia_kgm2:
      - 0.0005329242481356457
      - 0.030779155673485683
      - 0.03131017626290455
    - node: 7
      mass_kg: 0.6394289437115418
      cg_offset_m:
      - -0.036
      - 0
      - 0
      inertia_kgm2:
      - 0.0005329242481356457
      - 0.027623089906184905
      - 0.028154110495603766
    - node: 8
      mass_kg: 0.6394289437115418
      cg_offset_m:
      - -0.034
      - 0
      - 0
      inertia_kgm2:
      - 0.0005329242481356457
      - 0.02463735149775433
      - 0.025178391343577317
    - node: 9
      mass_kg: 0.6394289437115418
      cg_offset_m:
      - -0.032
      - 0
      - 0
      inertia_kgm2:
      - 0.0005329242481356457
      - 0.021831959704598083
      - 0.022362980294016944
    - node: 10
      mass_kg: 1.5631612872438727
      cg_offset_m:
      - -0.03
      - 0
      - 0
      inertia_kgm2:
      - 0.07498819727270349
      - 0.11185991908778067
      - 0.004803462168163347
  - name: rudder
    surface: fin
    root_m:
    - -0.74202
    - 0.1
    - 0.0
    tip_m:
    - -1.07818
    - 0.9
    - 0.0
    chord_axis:
    - -1.0
    - 0.0
    - 0.0
    elements: 8
    spar:
      EI_flap_Nm2: 14.030747343994893
      EI_chord_Nm2: 350.6182467091219
      GJ_Nm2: 18.563912318609397
      EA_N: 4675578.56452496
      mass_per_length_kgpm: 0.18032368637957694
      polar_inertia_per_length_kgm: 1.407086384819502e-05
    rigid_sections:
    - node: 0
      mass_kg: 0.009276941596279682
      cg_offset_m:
      - -0.1152
      - 0
      - 0
      inertia_kgm2:
      - 1.9326125898411835e-06
      - 6.412623196390517e-05
      - 6.605182416551133e-05
    - node: 1
      mass_kg: 0.018553883192559364
      cg_offset_m:
      - -0.1104
      - 0
      - 0
      inertia_kgm2:
      - 1.5464912369149482e-05
      - 0.00011774193982737671
      - 0.00013328708520492647
    - node: 2
      mass_kg: 0.018553883192559364
      cg_offset_m:
      - -0.1056
      - 0
      - 0
      inertia_kgm2:
      - 1.5464912369149482e-05
      - 0.00010771281377734462
      - 0.0001232579591548944
    - node: 3
      mass_kg: 0.018553883192559364
      cg_offset_m:
      - -0.1008
      - 0
      - 0
      inertia_kgm2:
      - 1.5464912369149482e-05
      - 9.818514402981414e-05
      - 0.00011362999814686358
    - node: 4
      mass_kg: 0.018553883192559364
      cg_offset_m:
      - -0.096
      - 0
      - 0
      inertia_kgm2:
      - 1.5464912369149482e-05
      - 8.905863932428496e-05
      - 0.00010450349344133437
    - node: 5
      mass_kg: 0.018553883192559364
      cg_offset_m:
      - -0.0912
      - 0
      - 0
      inertia_kgm2:
      - 1.5464912369149482e-05
      - 8.037341616495716e-05
      - 9.583832853410664e-05
    - node: 6
      mass_kg: 0.018553883192559364
      cg_offset_m:
      - -0.0864
      - 0
      - 0
      inertia_kgm2:
      - 1.5464912369149482e-05
      - 7.213950367788081e-05
      - 8.759438692098027e-05
    - node: 7
      mass_kg: 0.018553883192559364
      cg_offset_m:
      - -0.0816
      - 0
      - 0
      inertia_kgm2:
      - 1.5464912369149482e-05
      - 6.434687273700588e-05
      - 7.980175598010533e-05
    - node: 8
      mass_kg: 0.009276941596279682
      cg_offset_m:
      - -0.0768
      - 0
      - 0
      inertia_kgm2:
      - 1.9326125898411835e-06
      - 2.8502776234191195e-05
      - 3.0428368435797358e-05
    balance_masses:
    - node: 6
      mass_kg: 0.0
      arm_m: 0.06
  - name: stabilizer
    surface: stabilizer
    mirror: true
    root_m:
    - -0.97
    - 1.0
    - 0.0
    tip_m:
    - -1.4841
    - 1.0
    - 1.1
    chord_axis:
    - -1.0
    - 0.0
    - 0.0
    elements: 10
    spar:
    - EI_flap_Nm2: 166.05766938006136
      EI_chord_Nm2: 32.55816654310121
      GJ_Nm2: 41.31086873427834
      EA_N: 37107766.38511873
      mass_per_length_kgpm: 0.18553883192559364
      polar_inertia_per_length_kgm: 1.8553883192559363e-05
      elements: 2
    - EI_flap_Nm2: 137.19119384276422
      EI_chord_Nm2: 26.899342003174194
      GJ_Nm2: 35.28551744554228
      EA_N: 37107766.38511873
      mass_per_length_kgpm: 0.18553883192559364
      polar_inertia_per_length_kgm: 1.8553883192559363e-05
      elements: 2
    - EI_flap_Nm2: 12.515656707546679
      EI_chord_Nm2: 5.835005836757422
      GJ_Nm2: 29.24997097696065
      EA_N: 37107766.38511873
      mass_per_length_kgpm: 0.18553883192559364
      polar_inertia_per_length_kgm: 1.8553883192559363e-05
      elements: 2
    - EI_flap_Nm2: 9.178148252200897
      EI_chord_Nm2: 4.278937909295922
      GJ_Nm2: 23.224619688224593
      EA_N: 37107766.38511873
      mass_per_length_kgpm: 0.18553883192559364
      polar_inertia_per_length_kgm: 1.8553883192559363e-05
      elements: 2
    - EI_flap_Nm2: 5.840639796855116
      EI_chord_Nm2: 2.722869981834422
      GJ_Nm2: 17.199268399488542
      EA_N: 37107766.38511873
      mass_per_length_kgpm: 0.18553883192559364
      polar_inertia_per_length_kgm: 1.8553883192559363e-05
      elements: 2
    rigid_sections:
    - node: 0
      mass_kg: 0.010415702878088231
      cg_offset_m:
      - -0.009086381137659687
      - 0
      - 0
      inertia_kgm2:
      - 2.626044007487111e-06
      - 0.00018730857693703798
      - 0.00028626773996660523
    - node: 1
      mass_kg: 0.020831405756176462
      cg_offset_m:
      - -0.008586755331853385
      - 0
      - 0
      inertia_kgm2:
      - 2.1002319799542777e-05
      - 0.00034610485153425594
      - 0.0005112564475352074
    - node: 2
      mass_kg: 0.020831405756176462
      cg_offset_m:
      - -0.008087129526047085
      - 0
      - 0
      inertia_kgm2:
      - 2.1002319799542777e-05
      - 0.00030866342960047106
      - 0.00045346483974522116
    - node: 3
      mass_kg: 0.020831405756176462
      cg_offset_m:
      - -0.007587503720240783
      - 0
      - 0
      inertia_kgm2:
      - 2.1002319799542777e-05
      - 0.0002734542875651773
      - 0.0003991606565632511
    - node: 4
      mass_kg: 0.3114653393655269
      cg_offset_m:
      - -0.0070878779144344815
      - 0
      - 0
      inertia_kgm2:
      - 0.00031407090526755504
      - 0.003596562460664207
      - 0.005207347114378801
    - node: 5
      mass_kg: 0.3114653393655269
      cg_offset_m:
      - -0.006587250854508328
      - 0
      - 0
      inertia_kgm2:
      - 0.00031407090526755504
      - 0.0031373837888021287
      - 0.004499195580418839
    - node: 6
      mass_kg: 0.3114653393655269
      cg_offset_m:
      - -0.006087625048702027
      - 0
      - 0
      inertia_kgm2:
      - 0.00031407090526755504
      - 0.0027115815402251795
      - 0.0038426904416424914
    - node: 7
      mass_kg: 0.3114653393655269
      cg_offset_m:
      - -0.005587999242895726
      - 0
      - 0
      inertia_kgm2:
      - 0.00031407090526755504
      - 0.0023201671216995755
      - 0.00323783169804976
    - node: 8
      mass_kg: 0.013197051458916769
      cg_offset_m:
      - -0.005088373437089424
      - 0
      - 0
      inertia_kgm2:
      - 1.3306036118112027e-05
      - 8.31042258297734e-05
      - 0.00011370752349737846
    - node: 9
      mass_kg: 0.013197051458916769
      cg_offset_m:
      - -0.004588747631283124
      - 0
      - 0
      inertia_kgm2:
      - 1.3306036118112027e-05
      - 6.933518251758498e-05
      - 9.248801069272952e-05
    - node: 10
      mass_kg: 0.006598525729458384
      cg_offset_m:
      - -0.004089121825476822
      - 0
      - 0
      inertia_kgm2:
      - 1.6635022071712653e-06
      - 2.496826517831118e-05
      - 3.672419152678717e-05
  - name: elevator
    surface: stabilizer
    mirror: true
    root_m:
    - -1.135
    - 1.0
    - 0.0
    tip_m:
    - -1.55835
    - 1.0
    - 1.1
    chord_axis:
    - -1.0
    - 0.0
    - 0.0
    elements: 10
    spar:
    - EI_flap_Nm2: 4.549552115530021
      EI_chord_Nm2: 18.202182737827034
      GJ_Nm2: 0.14842173554725346
      EA_N: 3710776.638511873
      mass_per_length_kgpm: 0.03710776638511873
      polar_inertia_per_length_kgm: 3.710776638511873e-06
      elements: 2
    - EI_flap_Nm2: 3.942481501293541
      EI_chord_Nm2: 15.767938867320687
      GJ_Nm2: 0.12944223079865338
      EA_N: 3710776.638511873
      mass_per_length_kgpm: 0.03710776638511873
      polar_inertia_per_length_kgm: 3.710776638511873e-06
      elements: 2
    - EI_flap_Nm2: 3.336404455983798
      EI_chord_Nm2: 13.343630686081717
      GJ_Nm2: 0.11056314671009884
      EA_N: 3710776.638511873
      mass_per_length_kgpm: 0.03710776638511873
      polar_inertia_per_length_kgm: 3.710776638511873e-06
      elements: 2
    - EI_flap_Nm2: 2.7293338417473176
      EI_chord_Nm2: 10.919322504842746
      GJ_Nm2: 0.09158364196149876
      EA_N: 3710776.638511873
      mass_per_length_kgpm: 0.03710776638511873
      polar_inertia_per_length_kgm: 3.710776638511873e-06
      elements: 2
    - EI_flap_Nm2: 2.123256796437575
      EI_chord_Nm2: 8.492033616823562
      GJ_Nm2: 0.07263426341091234
      EA_N: 3710776.638511873
      mass_per_length_kgpm: 0.03710776638511873
      polar_inertia_per_length_kgm: 3.710776638511873e-06
      elements: 2
    rigid_sections:
    - node: 0
      mass_kg: 0.0021658201278259314
      cg_offset_m:
      - -0.032186328534289495
      - 0
      - 0
      inertia_kgm2:
      - 5.459965932683267e-07
      - 5.459965932683267e-06
      - 4.913969339414941e-06
    - node: 1
      mass_kg: 0.004331640255651863
      cg_offset_m:
      - -0.030414786642173376
      - 0
      - 0
      inertia_kgm2:
      - 4.367972746146613e-06
      - 1.3140250728934591e-05
      - 8.776314926176281e-06
    - node: 2
      mass_kg: 0.004331640255651863
      cg_offset_m:
      - -0.028643244750057258
      - 0
      - 0
      inertia_kgm2:
      - 4.367972746146613e-06
      - 1.2151199598799727e-05
      - 7.784236088500192e-06
    - node: 3
      mass_kg: 0.004331640255651863
      cg_offset_m:
      - -0.026871702857941136
      - 0
      - 0
      inertia_kgm2:
      - 4.367972746146613e-06
      - 1.122270261948945e-05
      - 6.8517021658016075e-06
    - node: 4
      mass_kg: 0.004331640255651863
      cg_offset_m:
      - -0.025110113448364994
      - 0
      - 0
      inertia_kgm2:
      - 4.367972746146613e-06
      - 1.0344667432532991e-05
      - 5.978713158080531e-06
    - node: 5
      mass_kg: 0.004331640255651863
      cg_offset_m:
      - -0.023338571556248876
      - 0
      - 0
      inertia_kgm2:
      - 4.367972746146613e-06
      - 9.533241811483575e-06
      - 5.165269065336961e-06
    - node: 6
      mass_kg: 0.004331640255651863
      cg_offset_m:
      - -0.021567029664132757
      - 0
      - 0
      inertia_kgm2:
      - 4.367972746146613e-06
      - 8.77934263371751e-06
      - 4.411369887570898e-06
    - node: 7
      mass_kg: 0.004331640255651863
      cg_offset_m:
      - -0.01979548777201664
      - 0
      - 0
      inertia_kgm2:
      - 4.367972746146613e-06
      - 8.084988370928955e-06
      - 3.7170156247823426e-06
    - node: 8
      mass_kg: 0.004331640255651863
      cg_offset_m:
      - -0.01802394587990052
      - 0
      - 0
      inertia_kgm2:
      - 4.367972746146613e-06
      - 7.449169787270831e-06
      - 3.0822062769712933e-06
    - node: 9
      mass_kg: 0.004331640255651863
      cg_offset_m:
      - -0.0162524039877844
      - 0
      - 0
      inertia_kgm2:
      - 4.367972746146613e-06
      - 6.873905354437288e-06
      - 2.505932608290675e-06
    - node: 10
      mass_kg: 0.0021658201278259314
      cg_offset_m:
      - -0.01448086209566828
      - 0
      - 0
      inertia_kgm2:
      - 5.459965932683267e-07
      - 1.5411031384856467e-06
      - 9.950056216326122e-07
    balance_masses:
    - node: 9
      mass_kg: 0.0
      arm_m: 0.05
  joints:
  - unit: stabilizer
    node: 0
    parent: fin
    parent_node: 10
  hinges:
  - control: rudder
    parent: fin
    attachments:
    - node: 0
      parent_node: 1
      slides: true
    - node: 2
      parent_node: 3
      actuator_stiffness_nmprad: 22.264659831071235
    - node: 5
      parent_node: 6
      slides: true
    - node: 8
      parent_node: 9
      slides: true
  - control: elevator
    parent: stabilizer
    attachments:
    - node: 1
      parent_node: 1
      slides: true
    - node: 3
      parent_node: 3
      slides: true
    - node: 5
      parent_node: 5
      actuator_stiffness_nmprad: 0.5935987173513282
    - node: 6
      parent_node: 6
      slides: true
    - node: 7
      parent_node: 7
      slides: true
    - node: 9
      parent_node: 9
      slides: true
    - node: 10
      parent_node: 10
      slides: true
