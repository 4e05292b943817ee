# One folder per PDE family; each builds a MODULE library with pdeode_add_plugin().
add_subdirectory(diffusion)
add_subdirectory(transport)
add_subdirectory(damped_wave)
add_subdirectory(heat_two_port)
