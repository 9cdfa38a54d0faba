"""Design layer: minimum-mass sizing against flutter (DESIGN.md section 6).

Sits on the aeroelastic layer and below the study layer: design parameters and their
derivatives, the reduced (Ritz) structural model, critical speeds with semi-analytic gradients,
the sizing problem and its drivers.
"""
