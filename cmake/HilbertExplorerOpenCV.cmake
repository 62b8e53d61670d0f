# Finds the three OpenCV modules the core uses (core, imgproc, imgcodecs) and exposes them as the
# imported target hilbert_explorer_deps::opencv.
#
# Why not just find_package(OpenCV): Debian's lean packages (libopencv-{core,imgproc,imgcodecs}-dev,
# ~40 MB) ship no OpenCVConfig.cmake; only the 150 MB libopencv-dev does. We use the config when it
# is there and fall back to finding headers and libraries by hand. Installed with the package config,
# so a consumer of hilbert_explorer finds OpenCV the same way.
if(TARGET hilbert_explorer_deps::opencv)
  return()
endif()
find_package(OpenCV QUIET CONFIG COMPONENTS core imgproc imgcodecs)
add_library(hilbert_explorer_deps::opencv INTERFACE IMPORTED)
if(OpenCV_FOUND)
  set_target_properties(hilbert_explorer_deps::opencv PROPERTIES
    INTERFACE_LINK_LIBRARIES "opencv_core;opencv_imgproc;opencv_imgcodecs")
else()
  find_path(HE_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
  find_library(HE_OPENCV_CORE opencv_core)
  find_library(HE_OPENCV_IMGPROC opencv_imgproc)
  find_library(HE_OPENCV_IMGCODECS opencv_imgcodecs)
  if(NOT HE_OPENCV_INCLUDE_DIR OR NOT HE_OPENCV_CORE OR NOT HE_OPENCV_IMGPROC OR NOT HE_OPENCV_IMGCODECS)
    message(FATAL_ERROR "OpenCV (core, imgproc, imgcodecs) not found: run scripts/install_deps.sh "
                        "or apt-get install libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev")
  endif()
  set_target_properties(hilbert_explorer_deps::opencv PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${HE_OPENCV_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${HE_OPENCV_IMGCODECS};${HE_OPENCV_IMGPROC};${HE_OPENCV_CORE}")
endif()
