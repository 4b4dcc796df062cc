add_subdirectory(servopneu)
