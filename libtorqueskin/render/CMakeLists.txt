# libtorqueskin_render: pictures (Embree ray casting, OpenImageIO output, labels, plots). Linked only
# into torqueskin-preview, so the main CLI never loads OpenImageIO's ~260 shared libraries. Its
# headers are its public interface: <render/raycast.h>, <render/image.h>, ...
add_library(torqueskin_render STATIC colormap.cpp font.cpp image.cpp plot.cpp raycast.cpp sheet.cpp text.cpp)
target_include_directories(torqueskin_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(torqueskin_render PUBLIC torqueskin_runtime PRIVATE embree OpenImageIO::OpenImageIO)
tsk_target_warnings(torqueskin_render)
