# Tools of the examples (issue: paper examples).

# factor_brdf: homomorphic factorization of an analytic BRDF into
# p(v) q(h) p(l) parabolic and cube maps (docs/brdf-factorization.md). The
# solver and parameterizations live in brdf_factorization so tests can use them.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(brdf_factorization STATIC factorization.cpp)
target_include_directories(brdf_factorization PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(brdf_factorization PUBLIC smash PRIVATE Eigen3::Eigen)
sh_warnings(brdf_factorization)

add_executable(factor_brdf factor_brdf.cpp)
target_link_libraries(factor_brdf PRIVATE brdf_factorization smash formats CLI11::CLI11 nlohmann_json::nlohmann_json)
sh_warnings(factor_brdf)

# image_psnr: the PSNR of one render against another over the pixels the
# object covers (scripts/figure1.sh: the factored satin panel against the
# analytic one, issue 19). OpenImageIO only.
add_executable(image_psnr image_psnr.cpp)
target_link_libraries(image_psnr PRIVATE OpenImageIO::OpenImageIO)
sh_warnings(image_psnr)
