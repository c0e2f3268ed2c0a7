# Verification suite (docs/verification.md): the DEM against closed forms.
# Label `verification` (default suite, all of it well under a minute on two
# cores in Release).
hfdem_test(test_verification_dynamics verification hfdem_lib test_verification_dynamics.cpp)
hfdem_test(test_verification_bonds verification hfdem_lib test_verification_bonds.cpp)
hfdem_test(test_verification_assemblies verification hfdem_lib test_verification_assemblies.cpp)
hfdem_test(test_verification_invariance verification hfdem_lib test_verification_invariance.cpp)
hfdem_test(test_verification_objectivity verification hfdem_lib test_verification_objectivity.cpp)
hfdem_test(test_verification_stiffness verification hfdem_lib test_verification_stiffness.cpp)
