if(GIMBAL_SANITIZE)
  # -O1 keeps the sanitized suite (Eigen-heavy simulations) within minutes.
  add_compile_options(-O1 -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
