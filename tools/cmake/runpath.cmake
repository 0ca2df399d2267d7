# l2d_install_runpath(<out-var> <install-dir>): the RUNPATH an installed binary in <install-dir>
# (relative to the prefix, as CMAKE_INSTALL_BINDIR, or absolute) needs to find the libraries in
# CMAKE_INSTALL_LIBDIR. With both relative (the usual case) it is $ORIGIN/<relative path>, so the
# prefix can be moved; when either is absolute (-DCMAKE_INSTALL_LIBDIR=/opt/l2d/lib64) the two are
# not a fixed distance apart and it is the library directory as configured (such a prefix cannot be
# moved, as the pkg-config files say, and must be installed at the configured CMAKE_INSTALL_PREFIX:
# `cmake --install BUILD --prefix P` with another P leaves the RUNPATH pointing at the configured one).
function(l2d_install_runpath out_var install_dir)
  if(IS_ABSOLUTE "${install_dir}" OR IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
    set(${out_var} "${CMAKE_INSTALL_FULL_LIBDIR}" PARENT_SCOPE)
  else()
    file(RELATIVE_PATH relative /${install_dir} /${CMAKE_INSTALL_LIBDIR})
    set(${out_var} "$ORIGIN/${relative}" PARENT_SCOPE)
  endif()
endfunction()
