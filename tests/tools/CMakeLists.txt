# The factor_brdf tool (examples/tools/): its solver library and the command line.
sh_test(factorization_test factorization_test.cpp)
target_link_libraries(factorization_test PRIVATE brdf_factorization smash)

add_test(NAME factor_brdf_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/factor_brdf_test.sh $<TARGET_FILE:factor_brdf> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/factor_brdf_work ${Python3_EXECUTABLE})
