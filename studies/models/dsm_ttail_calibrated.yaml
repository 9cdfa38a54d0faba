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
#     alpha = 0: 216 mm (the paper's 216 mm), on the converged solution: all FE DOFs and the
#     lattice refined four times (settings.mesh_refinement: 4 of the calibration study).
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
    - -0.75
    - 1.0
    - 0.0
    chord_m: 0.55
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
    span_start: 0.05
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
junctions:
- surface: fin
  edge: tip
  meets: stabilizer
  meets_edge: root
  fairing_span_fraction: 0.1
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
    - EI_flap_Nm2: 119.4715850919025
      EI_chord_Nm2: 423.911900576718
      GJ_Nm2: 219.1245215776622
      EA_N: 35268505.59810937
      mass_per_length_kgpm: 0.28214804478487493
      polar_inertia_per_length_kgm: 3.526850559810937e-05
      elements: 2
    - EI_flap_Nm2: 103.50979437112198
      EI_chord_Nm2: 367.3903138331556
      GJ_Nm2: 189.92706457408553
      EA_N: 35268505.59810937
      mass_per_length_kgpm: 0.28214804478487493
      polar_inertia_per_length_kgm: 3.526850559810937e-05
      elements: 2
    - EI_flap_Nm2: 413.8619452990784
      EI_chord_Nm2: 310.8687270895932
      GJ_Nm2: 160.72960757050888
      EA_N: 35268505.59810937
      mass_per_length_kgpm: 0.28214804478487493
      polar_inertia_per_length_kgm: 3.526850559810937e-05
      elements: 2
    - EI_flap_Nm2: 338.65731752473164
      EI_chord_Nm2: 254.34714034603078
      GJ_Nm2: 131.53215056693222
      EA_N: 35268505.59810937
      mass_per_length_kgpm: 0.28214804478487493
      polar_inertia_per_length_kgm: 3.526850559810937e-05
      elements: 2
    - EI_flap_Nm2: 263.3580927343164
      EI_chord_Nm2: 197.82555360246837
      GJ_Nm2: 102.23896419613071
      EA_N: 35268505.59810937
      mass_per_length_kgpm: 0.28214804478487493
      polar_inertia_per_length_kgm: 3.526850559810937e-05
      elements: 2
    rigid_sections:
    - node: 0
      mass_kg: 0.3061703036973957
      cg_offset_m:
      - -0.05
      - 0
      - 0
      inertia_kgm2:
      - 6.378627950423963e-05
      - 0.025512592840218586
      - 0.02557975649192281
    - node: 1
      mass_kg: 0.6123406073947913
      cg_offset_m:
      - -0.048
      - 0
      - 0
      inertia_kgm2:
      - 0.0005103478048782349
      - 0.047033745807729045
      - 0.04754227059920387
    - node: 2
      mass_kg: 0.6123406073947913
      cg_offset_m:
      - -0.046
      - 0
      - 0
      inertia_kgm2:
      - 0.0005103478048782349
      - 0.04319582285320198
      - 0.04370434764467682
    - node: 3
      mass_kg: 0.6123406073947913
      cg_offset_m:
      - -0.044
      - 0
      - 0
      inertia_kgm2:
      - 0.0005103478048782349
      - 0.039521011624242326
      - 0.04002953641571717
    - node: 4
      mass_kg: 0.6123406073947913
      cg_offset_m:
      - -0.042
      - 0
      - 0
      inertia_kgm2:
      - 0.0005103478048782349
      - 0.03600931212085008
      - 0.036517836912324915
    - node: 5
      mass_kg: 0.6123406073947913
      cg_offset_m:
      - -0.04
      - 0
      - 0
      inertia_kgm2:
      - 0.0005103478048782349
      - 0.03266072434302523
      - 0.03316924913450006
    - node: 6
      mass_kg: 0.6123406073947913
      cg_offset_m:
      - -0.038
      - 0
      - 0
      inertia_kgm2:
      - 0.0005103478048782349
      - 0.029475248290767773
      - 0.029983773082242607
    - node: 7
      mass_kg: 0.6123406073947913
      cg_offset_m:
      - -0.036
      - 0
      - 0
      inertia_kgm2:
      - 0.0005103478048782349
      - 0.026452883964077717
      - 0.026961408755552554
    - node: 8
      mass_kg: 0.6123406073947913
      cg_offset_m:
      - -0.034
      - 0
      - 0
      inertia_kgm2:
      - 0.0005103478048782349
      - 0.023593631362955062
      - 0.024111750961816215
    - node: 9
      mass_kg: 0.6123406073947913
      cg_offset_m:
      - -0.032
      - 0
      - 0
      inertia_kgm2:
      - 0.0005103478048782349
      - 0.020907085294786125
      - 0.02141561008626096
    - node: 10
      mass_kg: 1.4862588769549534
      cg_offset_m:
      - -0.03
      - 0
      - 0
      inertia_kgm2:
      - 0.07129999874511814
      - 0.10585110208590018
      - 0.004593241044263734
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
      EI_flap_Nm2: 13.335307927501352
      EI_chord_Nm2: 333.2397177594334
      GJ_Nm2: 17.643784827594715
      EA_N: 4443831.705361781
      mass_per_length_kgpm: 0.17138587314973147
      polar_inertia_per_length_kgm: 1.3373436041661471e-05
    rigid_sections:
    - node: 0
      mass_kg: 0.008817126399527342
      cg_offset_m:
      - -0.1152
      - 0
      - 0
      inertia_kgm2:
      - 1.836821899663696e-06
      - 6.0947790484949e-05
      - 6.277793996463468e-05
    - node: 1
      mass_kg: 0.017634252799054683
      cg_offset_m:
      - -0.1104
      - 0
      - 0
      inertia_kgm2:
      - 1.4698388008725581e-05
      - 0.00011190601505994702
      - 0.00012668065929699284
    - node: 2
      mass_kg: 0.017634252799054683
      cg_offset_m:
      - -0.1056
      - 0
      - 0
      inertia_kgm2:
      - 1.4698388008725581e-05
      - 0.00010237398651991746
      - 0.00011714863075696329
    - node: 3
      mass_kg: 0.017634252799054683
      cg_offset_m:
      - -0.1008
      - 0
      - 0
      inertia_kgm2:
      - 1.4698388008725581e-05
      - 9.331855940688937e-05
      - 0.00010799788335853491
    - node: 4
      mass_kg: 0.017634252799054683
      cg_offset_m:
      - -0.096
      - 0
      - 0
      inertia_kgm2:
      - 1.4698388008725581e-05
      - 8.464441343546249e-05
      - 9.932373738710801e-05
    - node: 5
      mass_kg: 0.017634252799054683
      cg_offset_m:
      - -0.0912
      - 0
      - 0
      inertia_kgm2:
      - 1.4698388008725581e-05
      - 7.638967671979689e-05
      - 9.108806472852246e-05
    - node: 6
      mass_kg: 0.017634252799054683
      cg_offset_m:
      - -0.0864
      - 0
      - 0
      inertia_kgm2:
      - 1.4698388008725581e-05
      - 6.856388128843261e-05
      - 8.325273726861817e-05
    - node: 7
      mass_kg: 0.017634252799054683
      cg_offset_m:
      - -0.0816
      - 0
      - 0
      inertia_kgm2:
      - 1.4698388008725581e-05
      - 6.115749511282965e-05
      - 7.58463510930152e-05
    - node: 8
      mass_kg: 0.008817126399527342
      cg_offset_m:
      - -0.0768
      - 0
      - 0
      inertia_kgm2:
      - 1.836821899663696e-06
      - 2.7090025110764006e-05
      - 2.8920174590449683e-05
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
    - EI_flap_Nm2: 158.04658621249155
      EI_chord_Nm2: 31.19515494044105
      GJ_Nm2: 39.016694523968475
      EA_N: 35268505.59810937
      mass_per_length_kgpm: 0.17634252799054684
      polar_inertia_per_length_kgm: 1.7634252799054684e-05
      elements: 2
    - EI_flap_Nm2: 130.57270962679496
      EI_chord_Nm2: 25.773230825945788
      GJ_Nm2: 33.32595748950022
      EA_N: 35268505.59810937
      mass_per_length_kgpm: 0.17634252799054684
      polar_inertia_per_length_kgm: 1.7634252799054684e-05
      elements: 2
    - EI_flap_Nm2: 11.899012747803287
      EI_chord_Nm2: 5.550844503241309
      GJ_Nm2: 27.62559145835774
      EA_N: 35268505.59810937
      mass_per_length_kgpm: 0.17634252799054684
      polar_inertia_per_length_kgm: 1.7634252799054684e-05
      elements: 2
    - EI_flap_Nm2: 8.72594268172241
      EI_chord_Nm2: 4.070556163612207
      GJ_Nm2: 21.934854423889483
      EA_N: 35268505.59810937
      mass_per_length_kgpm: 0.17634252799054684
      polar_inertia_per_length_kgm: 1.7634252799054684e-05
      elements: 2
    - EI_flap_Nm2: 5.552872615641534
      EI_chord_Nm2: 2.5902678239831047
      GJ_Nm2: 16.244117389421227
      EA_N: 35268505.59810937
      mass_per_length_kgpm: 0.17634252799054684
      polar_inertia_per_length_kgm: 1.7634252799054684e-05
      elements: 2
    rigid_sections:
    - node: 0
      mass_kg: 0.009857695231097984
      cg_offset_m:
      - -0.009025078883929276
      - 0
      - 0
      inertia_kgm2:
      - 2.4853571374158244e-06
      - 0.00017619073319916152
      - 0.0002697485762055533
    - node: 1
      mass_kg: 0.01971539046219597
      cg_offset_m:
      - -0.008528823857694488
      - 0
      - 0
      inertia_kgm2:
      - 1.9877148009424415e-05
      - 0.0003255615335548971
      - 0.00048175424452164776
    - node: 2
      mass_kg: 0.01971539046219597
      cg_offset_m:
      - -0.008032568831459698
      - 0
      - 0
      inertia_kgm2:
      - 1.9877148009424415e-05
      - 0.00029034247583523804
      - 0.00042729751838199557
    - node: 3
      mass_kg: 0.01971539046219597
      cg_offset_m:
      - -0.007536313805224909
      - 0
      - 0
      inertia_kgm2:
      - 1.9877148009424415e-05
      - 0.00025722319933463723
      - 0.0003761269739921499
    - node: 4
      mass_kg: 0.29642088779371767
      cg_offset_m:
      - -0.007040058778990121
      - 0
      - 0
      inertia_kgm2:
      - 0.0002989005992102674
      - 0.0034019292739075222
      - 0.004934186431892052
    - node: 5
      mass_kg: 0.29642088779371767
      cg_offset_m:
      - -0.0065428092537047604
      - 0
      - 0
      inertia_kgm2:
      - 0.0002989005992102674
      - 0.0029675997209395767
      - 0.004263182249946785
    - node: 6
      mass_kg: 0.29642088779371767
      cg_offset_m:
      - -0.0060465542274699725
      - 0
      - 0
      inertia_kgm2:
      - 0.0002989005992102674
      - 0.0025648403777688597
      - 0.003641115259391636
    - node: 7
      mass_kg: 0.29642088779371767
      cg_offset_m:
      - -0.005550299201235183
      - 0
      - 0
      inertia_kgm2:
      - 0.0002989005992102674
      - 0.002194607917419532
      - 0.0030679854602266047
    - node: 8
      mass_kg: 0.012682896110815738
      cg_offset_m:
      - -0.005054044175000394
      - 0
      - 0
      inertia_kgm2:
      - 1.2787634742361514e-05
      - 7.937856199615504e-05
      - 0.00010880044535219836
    - node: 9
      mass_kg: 0.012682896110815738
      cg_offset_m:
      - -0.004557789148765606
      - 0
      - 0
      inertia_kgm2:
      - 1.2787634742361514e-05
      - 6.622680169430142e-05
      - 8.84966662152294e-05
    - node: 10
      mass_kg: 0.006341448055407869
      cg_offset_m:
      - -0.0040615341225308165
      - 0
      - 0
      inertia_kgm2:
      - 1.5986923851396112e-06
      - 2.3848907388328618e-05
      - 3.51393493624544e-05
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
    - EI_flap_Nm2: 4.314178064303741
      EI_chord_Nm2: 17.260480921171553
      GJ_Nm2: 0.14109869067520345
      EA_N: 3526850.559810937
      mass_per_length_kgpm: 0.035268505598109366
      polar_inertia_per_length_kgm: 3.526850559810937e-06
      elements: 2
    - EI_flap_Nm2: 3.7385146449349738
      EI_chord_Nm2: 14.952174247761599
      GJ_Nm2: 0.12305562400564092
      EA_N: 3526850.559810937
      mass_per_length_kgpm: 0.035268505598109366
      polar_inertia_per_length_kgm: 3.526850559810937e-06
      elements: 2
    - EI_flap_Nm2: 3.1637933915553536
      EI_chord_Nm2: 12.653289234243118
      GJ_Nm2: 0.10510802329729298
      EA_N: 3526850.559810937
      mass_per_length_kgpm: 0.035268505598109366
      polar_inertia_per_length_kgm: 3.526850559810937e-06
      elements: 2
    - EI_flap_Nm2: 2.588129972186586
      EI_chord_Nm2: 10.35440422072464
      GJ_Nm2: 0.08706495662773044
      EA_N: 3526850.559810937
      mass_per_length_kgpm: 0.035268505598109366
      polar_inertia_per_length_kgm: 3.526850559810937e-06
      elements: 2
    - EI_flap_Nm2: 2.013408718806965
      EI_chord_Nm2: 8.052692709238714
      GJ_Nm2: 0.06905052974653227
      EA_N: 3526850.559810937
      mass_per_length_kgpm: 0.035268505598109366
      polar_inertia_per_length_kgm: 3.526850559810937e-06
      elements: 2
    rigid_sections:
    - node: 0
      mass_kg: 0.002048193417451775
      cg_offset_m:
      - -0.03241687396513069
      - 0
      - 0
      inertia_kgm2:
      - 5.163432613426889e-07
      - 5.1634326134268885e-06
      - 4.6470893520842004e-06
    - node: 1
      mass_kg: 0.00409638683490355
      cg_offset_m:
      - -0.03063264280687674
      - 0
      - 0
      inertia_kgm2:
      - 4.1307460907415115e-06
      - 1.2426597528062497e-05
      - 8.29966913241409e-06
    - node: 2
      mass_kg: 0.00409638683490355
      cg_offset_m:
      - -0.028848411648622795
      - 0
      - 0
      inertia_kgm2:
      - 4.1307460907415115e-06
      - 1.149126223025134e-05
      - 7.361470563283106e-06
    - node: 3
      mass_kg: 0.00409638683490355
      cg_offset_m:
      - -0.027064180490368846
      - 0
      - 0
      inertia_kgm2:
      - 4.1307460907415115e-06
      - 1.0613192358836785e-05
      - 6.479582996775444e-06
    - node: 4
      mass_kg: 0.00409638683490355
      cg_offset_m:
      - -0.02528997310266689
      - 0
      - 0
      inertia_kgm2:
      - 4.1307460907415115e-06
      - 9.782843676086066e-06
      - 5.654006432891108e-06
    - node: 5
      mass_kg: 0.00409638683490355
      cg_offset_m:
      - -0.023505741944412944
      - 0
      - 0
      inertia_kgm2:
      - 4.1307460907415115e-06
      - 9.01548696237161e-06
      - 4.884740871630096e-06
    - node: 6
      mass_kg: 0.00409638683490355
      cg_offset_m:
      - -0.021721510786158995
      - 0
      - 0
      inertia_kgm2:
      - 4.1307460907415115e-06
      - 8.30253240373392e-06
      - 4.171786312992409e-06
    - node: 7
      mass_kg: 0.00409638683490355
      cg_offset_m:
      - -0.019937279627905053
      - 0
      - 0
      inertia_kgm2:
      - 4.1307460907415115e-06
      - 7.645888847719559e-06
      - 3.515142756978047e-06
    - node: 8
      mass_kg: 0.00409638683490355
      cg_offset_m:
      - -0.018153048469651108
      - 0
      - 0
      inertia_kgm2:
      - 4.1307460907415115e-06
      - 7.044601870555244e-06
      - 2.914810203587009e-06
    - node: 9
      mass_kg: 0.00409638683490355
      cg_offset_m:
      - -0.01636881731139716
      - 0
      - 0
      inertia_kgm2:
      - 4.1307460907415115e-06
      - 6.500580319787531e-06
      - 2.36983422904602e-06
    - node: 10
      mass_kg: 0.002048193417451775
      cg_offset_m:
      - -0.014584586153143213
      - 0
      - 0
      inertia_kgm2:
      - 5.163432613426889e-07
      - 1.4574051017935045e-06
      - 9.40966398073488e-07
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
      actuator_stiffness_nmprad: 21.16110335886562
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
      actuator_stiffness_nmprad: 0.5636659280002158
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
