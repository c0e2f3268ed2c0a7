// placeholder until the flow module lands (delete when flow/*.cpp exist)
