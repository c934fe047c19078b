# Dependencies of spacs::plant's public interface (Eigen types in its headers),
# included by spacsConfig.cmake when the plant emulator is installed.
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.4 NO_MODULE)
