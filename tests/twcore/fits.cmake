# twcore_fits: FITS map I/O (CFITSIO). The raw-CFITSIO helper of the tests
# (test_fits_raw.hpp) writes files twmock would not, so the tests link CFITSIO.
twmock_test(test_twcore_fits
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_fits_roundtrip.cpp
          ${CMAKE_CURRENT_LIST_DIR}/test_fits_user_ext.cpp
          ${CMAKE_CURRENT_LIST_DIR}/test_fits_errors.cpp
          ${CMAKE_CURRENT_LIST_DIR}/test_fits_atomic.cpp
          ${CMAKE_CURRENT_LIST_DIR}/test_fits_wcs.cpp
          ${CMAKE_CURRENT_LIST_DIR}/test_fits_survey.cpp
          ${CMAKE_CURRENT_LIST_DIR}/test_fits_layout_write.cpp
  LIBS twcore_fits twcore_tw PkgConfig::CFITSIO)

# astropy check: a writer makes a sample file, scripts/check_fits_astropy.py
# opens it with astropy.io.fits and astropy.wcs; skipped (exit 77) when
# astropy cannot be imported.
add_executable(fits_sample_writer ${CMAKE_CURRENT_LIST_DIR}/test_fits_sample_writer.cpp)
target_link_libraries(fits_sample_writer PRIVATE twcore_fits PkgConfig::CFITSIO)
twmock_require_layer_deferred(fits_sample_writer twcore)
find_program(TWMOCK_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TWMOCK_SYSTEM_PYTHON)
  set(fits_sample ${CMAKE_BINARY_DIR}/test-scratch/fits_sample.fits)
  add_test(NAME fits_sample_write COMMAND fits_sample_writer ${fits_sample})
  set_tests_properties(fits_sample_write PROPERTIES FIXTURES_SETUP fits_sample)
  add_test(NAME fits_astropy_check
    COMMAND ${TWMOCK_SYSTEM_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/check_fits_astropy.py ${fits_sample}
            --expect-shape 15 21 --expect-centre 10 7 --expect-spaxel 0.4
            --expect-ext FLUX,VEL,SIGMA,FLUX_ERR,VEL_ERR,BINID,MASK,LOSVD)
  set_tests_properties(fits_astropy_check PROPERTIES FIXTURES_REQUIRED fits_sample SKIP_RETURN_CODE 77)
  # The same maps with a celestial WCS (RA, Dec of the centre given).
  set(fits_sky_sample ${CMAKE_BINARY_DIR}/test-scratch/fits_sky_sample.fits)
  add_test(NAME fits_sky_sample_write COMMAND fits_sample_writer ${fits_sky_sample} 150.25 -20.5)
  set_tests_properties(fits_sky_sample_write PROPERTIES FIXTURES_SETUP fits_sky_sample)
  add_test(NAME fits_astropy_sky_check
    COMMAND ${TWMOCK_SYSTEM_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/check_fits_astropy.py ${fits_sky_sample}
            --expect-shape 15 21 --expect-centre 10 7 --expect-spaxel 0.4 --expect-sky 150.25 -20.5)
  set_tests_properties(fits_astropy_sky_check PROPERTIES FIXTURES_REQUIRED fits_sky_sample SKIP_RETURN_CODE 77)
endif()
