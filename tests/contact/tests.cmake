# Contact law tests: normal impact, oblique impact, tangential history, sliding and rolling.
dem_add_test(contact_normal_impact_test contact/normal_impact_test.cpp)
dem_add_test(contact_oblique_impact_test contact/oblique_impact_test.cpp)
dem_add_test(contact_rolling_test contact/rolling_test.cpp)
dem_add_test(contact_tangential_history_test contact/tangential_history_test.cpp)
