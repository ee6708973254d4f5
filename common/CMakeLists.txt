# common/: the base layer every other layer may use (and which uses none): checked file output,
# folder locks, numbers as text, whole-file reading, CSV text, image limits,
# random streams, quantiles. No Bullet, no GL, no YAML.
add_library(hybridnav_common STATIC
  csv_text.cpp
  file_output.cpp
  folder_lock.cpp
  number_text.cpp
  text_file.cpp
)
target_link_libraries(hybridnav_common PUBLIC hybridnav_options)
