# pickline::config: the TOML configuration, its schema, checks and reference.
add_library(pickline_config STATIC
  apply_override.cpp
  builtin_schema.cpp
  describe_config.cpp
  key_checks.cpp
  load_config.cpp
  nearest_name.cpp
  parse_config.cpp
  schema_reference.cpp
  validate_config.cpp)
add_library(pickline::config ALIAS pickline_config)
pickline_target_defaults(pickline_config)
target_link_libraries(pickline_config PUBLIC pickline::core)

# Debian's libtomlplusplus (3.3.0) is compiled with exceptions: it exports only the throwing
# toml::v3::ex::parse, so TOML_EXCEPTIONS=0 with TOML_HEADER_ONLY=0 fails to link. The parser is
# therefore compiled header-only, without exceptions, into parse_config.cpp (the one file that
# includes toml++); only the package's headers are used, never its compiled library or its
# TOML_HEADER_ONLY=0 flag.
set_source_files_properties(parse_config.cpp PROPERTIES
  COMPILE_DEFINITIONS "TOML_HEADER_ONLY=1;TOML_EXCEPTIONS=0;TOML_ENABLE_FORMATTERS=0")
target_include_directories(pickline_config SYSTEM PRIVATE
  $<TARGET_PROPERTY:PkgConfig::TOMLPP,INTERFACE_INCLUDE_DIRECTORIES>)
