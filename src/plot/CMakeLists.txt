# Figures (Cairo). The run directory plot reads the scenario and the trajectory files.
uavplan_component(plot
  PUBLIC_COMPONENTS core map scenario sim vehicle
  PRIVATE_COMPONENTS formats scenario_io
  PRIVATE_LIBRARIES nlohmann_json::nlohmann_json PkgConfig::CAIRO
  SOURCES
    altitude_profile.cpp
    axis_ticks.cpp
    canvas_text.cpp
    figure_format.cpp
    figure_scene.cpp
    figure_surface.cpp
    legend.cpp
    marching_squares.cpp
    markers.cpp
    mission_figures.cpp
    perspective_camera.cpp
    perspective_panel.cpp
    plot_frame.cpp
    profile_panel.cpp
    run_directory_plot.cpp
    run_figures.cpp
    terrain_colour_map.cpp
    top_panel.cpp
)
