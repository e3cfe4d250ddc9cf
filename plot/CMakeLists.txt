# Figures and point-cloud pictures. Text is TrueType through OpenCV's freetype module
# (Debian: libopencv-contrib-dev, and the font from fonts-dejavu-core).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs freetype)
omniprof_add_library(NAME omniprof_plot EXPORT_NAME plot SOURCES
  src/cloud_view.cpp
  src/design_figures.cpp
  src/plot_canvas.cpp
  src/plot_heat_map.cpp
  src/plot_line.cpp
  src/plot_ticks.cpp
  COMPONENTS core io
  PACKAGES "fmt" "OpenCV 4 COMPONENTS core imgproc imgcodecs freetype"
  PKGCONFIG fmt opencv4
)
target_link_libraries(omniprof_plot
  PUBLIC omniprof::core omniprof::io
  PRIVATE fmt::fmt ${OpenCV_LIBS} opencv_freetype)
