# firmware/: the application that runs on the gimbal electronics (scheduler, estimation task,
# guidance, modes, health, telemetry, and the app that wires them to the drivers). Portable
# core: no exceptions, no RTTI, no heap after start-up, no OS headers, no clock reads.
# Each subfolder is added once it holds a CMakeLists.txt.
gimbal_add_subdirectories()
