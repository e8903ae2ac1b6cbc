# The Blender add-on (docs/blender.md) as the zip that Blender's Preferences >
# Add-ons > Install takes: the oba_blender folder with its Python files only.
file(GLOB addon_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/oba_blender/*.py)
set(OBA_BLENDER_ZIP ${CMAKE_CURRENT_BINARY_DIR}/oba_blender.zip CACHE INTERNAL "the add-on's zip")
set(relative "")
foreach(f ${addon_files})
  file(RELATIVE_PATH r ${CMAKE_CURRENT_SOURCE_DIR} ${f})
  list(APPEND relative ${r})
endforeach()
add_custom_command(OUTPUT ${OBA_BLENDER_ZIP}
  COMMAND ${CMAKE_COMMAND} -E rm -f ${OBA_BLENDER_ZIP}
  COMMAND ${CMAKE_COMMAND} -E tar cf ${OBA_BLENDER_ZIP} --format=zip ${relative}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  DEPENDS ${addon_files}
  COMMENT "Zipping the Blender add-on")
add_custom_target(blender_addon ALL DEPENDS ${OBA_BLENDER_ZIP})

# Installed beside the viewer and the scenes, for Preferences > Add-ons >
# Install from PREFIX/share/oba/oba_blender.zip (and in the Debian package).
include(GNUInstallDirs)
install(FILES ${OBA_BLENDER_ZIP} DESTINATION ${CMAKE_INSTALL_DATADIR}/oba)
