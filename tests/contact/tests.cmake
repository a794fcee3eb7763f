# Contact law tests: normal impact, oblique impact, sliding and rolling (the tangential
# history's carry through rebuilds and sorts is the World's: tests/world).
dem_add_test(contact_normal_impact_test contact/normal_impact_test.cpp)
dem_add_test(contact_oblique_impact_test contact/oblique_impact_test.cpp)
dem_add_test(contact_rolling_test contact/rolling_test.cpp)
