# radio: the CC2420 chip model and the medium (propagation, SINR, CCA, pcap); may include firmware (frame and register definitions).
pkg_check_modules(LIBPCAP REQUIRED IMPORTED_TARGET libpcap)
find_package(OpenSSL REQUIRED)   # libcrypto: AES-128 for the CC2420 security engine
add_library(alley_radio STATIC cc2420_model.cpp cc2420_spi.cpp cc2420_frames.cpp cc2420_ack.cpp
  cc2420_security.cpp cc2420_security_ops.cpp medium.cpp capture_tap.cpp)
target_include_directories(alley_radio PUBLIC ${ALLEY_HOST_SIM_DIR})
target_link_libraries(alley_radio PUBLIC PkgConfig::LIBPCAP alley_fw_host fmt::fmt PRIVATE OpenSSL::Crypto)
