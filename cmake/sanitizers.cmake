if(GIMBAL_SANITIZE)
  # -O1 keeps the sanitized suite (Eigen-heavy simulations) within minutes.
  # -fno-sanitize=vptr: UBSan's vptr check needs the typeinfo of every polymorphic class, and
  # the portable core and the board adapters are built with -fno-rtti by design.
  add_compile_options(-O1 -fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()
