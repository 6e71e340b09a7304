# render::render, the one entry point over the three renderers.
illum_test(render_test SOURCES render_test.cpp LIBS illum_render illum_io LABEL unit)
