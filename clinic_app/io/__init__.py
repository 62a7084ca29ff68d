"""clinic_app.io"""
