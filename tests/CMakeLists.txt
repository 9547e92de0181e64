poise_add_subdirs()
